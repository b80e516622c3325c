//! `grove world`: the simulated table of a team spread over processes. It is physics only:
//! it carries out each arm motion, grasp and release an agent's body asks for (taking the
//! motion's time, sped up), sends every change to every agent's copy of the world, and lets go
//! of what a dead agent's gripper held. By default it is also the zenoh router the agents
//! connect to.

use super::wire::{Act, ActError, ActReply, WorldState};
use super::{TeamArgs, DEFAULT_ENDPOINT};
use anyhow::Context;
use grove_agents::world::{lock, GripFailure, GRIP_SECONDS};
use grove_agents::SharedWorld;
use grove_framework::runtime::net::{Endpoints, Keys, ZenohTransport};
use nalgebra::Point3;
use std::collections::BTreeSet;
use std::process::ExitCode;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;
use std::time::Duration;

/// Arguments of `grove world`.
#[derive(clap::Args)]
pub struct Args {
    /// The table and the team (the same for every process of the team).
    #[command(flatten)]
    pub team: TeamArgs,
    /// zenoh endpoints to listen on (default `tcp/127.0.0.1:7447` unless `--zenoh-config`
    /// says where); repeatable.
    #[arg(long, value_name = "ENDPOINT")]
    pub listen: Vec<String>,
    /// zenoh endpoints to connect to; repeatable.
    #[arg(long, value_name = "ENDPOINT")]
    pub connect: Vec<String>,
}

/// The world process's state.
struct Table {
    world: SharedWorld,
    seq: AtomicU64,
    /// The robots whose agents are alive: a motion or grasp that ends after its agent died
    /// does nothing (its gripper let go when it died).
    alive: std::sync::Mutex<BTreeSet<usize>>,
    speed: f64,
    keys: Keys,
    session: grove_framework::runtime::net::engine::Session,
}

impl Table {
    /// The state now, numbered anew (call with every change).
    fn changed(&self) -> WorldState {
        let seq = self.seq.fetch_add(1, Ordering::SeqCst) + 1;
        WorldState::capture(&lock(&self.world), seq)
    }

    fn now(&self) -> WorldState {
        WorldState::capture(&lock(&self.world), self.seq.load(Ordering::SeqCst))
    }

    async fn publish(&self, state: &WorldState) {
        match serde_json::to_vec(state) {
            Ok(bytes) => {
                if let Err(e) = self.session.put(self.keys.world("state"), bytes).await {
                    tracing::warn!(%e, "could not publish the world's state");
                }
            }
            Err(e) => tracing::warn!(%e, "could not encode the world's state"),
        }
    }

    async fn wait(&self, seconds: f32) {
        if seconds > 0.0 && seconds.is_finite() {
            tokio::time::sleep(Duration::from_secs_f64(f64::from(seconds) / self.speed)).await;
        }
    }

    fn still_alive(&self, robot: usize) -> Result<(), ActError> {
        let alive = self.alive.lock().unwrap_or_else(|p| p.into_inner());
        if alive.contains(&robot) {
            Ok(())
        } else {
            Err(ActError::Other("the robot's agent is gone".into()))
        }
    }

    /// Carries `act` out for `robot`, as the in-process body does, on the sped-up clock.
    async fn act(&self, robot: usize, act: Act) -> Result<(), ActError> {
        match act {
            Act::Move { to } => {
                let to = Point3::from(to);
                let seconds = {
                    let w = lock(&self.world);
                    if !w.reaches(robot, &to) {
                        return Err(ActError::Unreachable(format!(
                            "({:.2}, {:.2}, {:.2})",
                            to.x, to.y, to.z
                        )));
                    }
                    let r = &w.robots[robot];
                    (to - r.gripper).norm() / r.profile.arm_speed
                };
                self.wait(seconds).await;
                self.still_alive(robot)?;
                lock(&self.world).move_gripper(robot, to);
                Ok(())
            }
            Act::Close { object } => {
                self.wait(GRIP_SECONDS).await;
                self.still_alive(robot)?;
                let mut w = lock(&self.world);
                let o = w
                    .object(&object)
                    .ok_or_else(|| ActError::UnknownObject(object.clone()))?;
                match w.grip(robot, o) {
                    Ok(()) => Ok(()),
                    Err(GripFailure::Slipped) => Err(ActError::GraspFailed(object)),
                    Err(GripFailure::NotThere) => Err(ActError::Other(format!(
                        "the gripper is not at {object} (it moved)"
                    ))),
                    Err(GripFailure::Taken) => Err(ActError::Other(format!(
                        "{object} is held by another robot"
                    ))),
                }
            }
            Act::Open => {
                self.wait(GRIP_SECONDS).await;
                lock(&self.world).release(robot);
                Ok(())
            }
        }
    }
}

/// Runs `grove world`.
pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let setup = args.team.setup()?;
    let roster = args.team.roster(&setup)?;
    let mut listen = args.listen.clone();
    if listen.is_empty() && args.team.zenoh_config.is_none() {
        listen.push(DEFAULT_ENDPOINT.to_string());
    }
    let config = args.team.zenoh(&Endpoints {
        listen,
        connect: args.connect.clone(),
        connect_timeout: None,
    })?;
    args.team.watch_stdin();
    let rt = super::runtime()?;
    rt.block_on(async move {
        let net = ZenohTransport::open(config, roster.clone(), None).await?;
        let keys = roster.keys();
        let table = Arc::new(Table {
            world: setup.world.clone().shared(),
            seq: AtomicU64::new(0),
            alive: std::sync::Mutex::new(BTreeSet::new()),
            speed: args.team.speed,
            keys: keys.clone(),
            session: net.session().clone(),
        });
        let handle = tokio::runtime::Handle::current();
        let t = table.clone();
        let h = handle.clone();
        let _state = net
            .session()
            .declare_queryable(keys.world("state"))
            .callback(move |query| {
                let bytes = serde_json::to_vec(&t.now()).unwrap_or_default();
                h.spawn(async move {
                    let key = query.key_expr().clone();
                    if let Err(e) = query.reply(key, bytes).await {
                        tracing::warn!(%e, "could not answer a state query");
                    }
                });
            })
            .await
            .map_err(|e| anyhow::anyhow!("zenoh: {e}"))?;
        let t = table.clone();
        let roster_names = roster.names().to_vec();
        let acts = net
            .session()
            .declare_queryable(keys.world("act/*"))
            .callback(move |query| {
                let t = t.clone();
                let names = roster_names.clone();
                handle.spawn(async move {
                    let key = query.key_expr().clone();
                    let robot = key
                        .as_str()
                        .rsplit('/')
                        .next()
                        .and_then(|n| names.iter().position(|m| m == n));
                    let act = query
                        .payload()
                        .map(|p| p.to_bytes().to_vec())
                        .and_then(|b| serde_json::from_slice::<Act>(&b).ok());
                    let (Some(robot), Some(act)) = (robot, act) else {
                        tracing::warn!(key = %key, "dropped an act the world cannot read");
                        return;
                    };
                    let result = t.act(robot, act).await;
                    let state = t.changed();
                    t.publish(&state).await;
                    let reply = ActReply { result, state };
                    let bytes = serde_json::to_vec(&reply).unwrap_or_default();
                    if let Err(e) = query.reply(key, bytes).await {
                        tracing::warn!(%e, "could not answer an act");
                    }
                });
            })
            .await
            .map_err(|e| anyhow::anyhow!("zenoh: {e}"))?;
        // Dead agents let go; the world ends once every agent it saw is done or gone.
        let mut presence = net.presence();
        let mut seen: BTreeSet<String> = BTreeSet::new();
        loop {
            let p = presence.borrow_and_update().clone();
            let gone: Vec<String> = seen.difference(&p.alive).cloned().collect();
            for name in gone {
                seen.remove(&name);
                if let Some(r) = roster.index(&name) {
                    lock(&table.world).release(r);
                    tracing::info!(agent = %name, "an agent left: its gripper lets go");
                    let state = table.changed();
                    table.publish(&state).await;
                }
            }
            seen.extend(p.alive.iter().cloned());
            *table.alive.lock().unwrap_or_else(|p| p.into_inner()) =
                p.alive.iter().filter_map(|n| roster.index(n)).collect();
            let everyone_over = !p.done.is_empty()
                && roster
                    .names()
                    .iter()
                    .all(|n| p.done.contains(n) || !p.alive.contains(n));
            if everyone_over {
                break;
            }
            if presence.changed().await.is_err() {
                break;
            }
        }
        drop(acts);
        net.close().await;
        anyhow::Ok(())
    })
    .context("the world process")?;
    Ok(ExitCode::SUCCESS)
}
