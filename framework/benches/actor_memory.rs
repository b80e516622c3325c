//! What one ractor actor costs before grove puts anything in it: spawns 100,000 actors with a
//! `u64` message and no state on one thread, sends each one message, and prints the resident
//! memory and the time per actor. `grove bench` reports about 8.2 KiB per actor for a whole
//! team; this is the part that belongs to ractor (README, Performance).
//!
//! `cargo bench -p grove-framework --bench actor_memory`

use ractor::{Actor, ActorProcessingErr, ActorRef};
use std::time::Instant;

/// An actor with nothing to do.
struct Bare;

impl Actor for Bare {
    type Msg = u64;
    type State = ();
    type Arguments = ();

    async fn pre_start(&self, _myself: ActorRef<u64>, _args: ()) -> Result<(), ActorProcessingErr> {
        Ok(())
    }

    async fn handle(
        &self,
        _myself: ActorRef<u64>,
        _msg: u64,
        _state: &mut (),
    ) -> Result<(), ActorProcessingErr> {
        Ok(())
    }
}

/// The process's resident memory in KiB (Linux), if it can be read.
fn resident_kib() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    status
        .lines()
        .find(|l| l.starts_with("VmRSS:"))?
        .split_whitespace()
        .nth(1)?
        .parse()
        .ok()
}

const ACTORS: usize = 100_000;
const ROUNDS: usize = 8;

fn main() {
    let rt = tokio::runtime::Builder::new_current_thread()
        .enable_all()
        .build()
        .expect("a tokio runtime");
    rt.block_on(async {
        let before = resident_kib();
        let started = Instant::now();
        let mut actors = Vec::with_capacity(ACTORS);
        for _ in 0..ACTORS {
            let (actor, _) = Actor::spawn(None, Bare, ()).await.expect("spawn");
            actors.push(actor);
        }
        let spawned = started.elapsed();
        let after = resident_kib();
        let sent = Instant::now();
        for round in 0..ROUNDS {
            for a in &actors {
                let _ = a.cast(round as u64);
            }
            // Let every actor take its message.
            for _ in 0..4 {
                tokio::task::yield_now().await;
            }
        }
        let messages = sent.elapsed();
        for a in &actors {
            a.stop(None);
        }
        match (before, after) {
            (Some(b), Some(a)) => println!(
                "{ACTORS} bare ractor actors: {:.2} KiB each resident",
                a.saturating_sub(b) as f64 / ACTORS as f64
            ),
            _ => println!("resident memory cannot be read here"),
        }
        println!(
            "spawn: {:.2} µs per actor; {} messages: {:.0} ns each",
            spawned.as_secs_f64() * 1e6 / ACTORS as f64,
            ACTORS * ROUNDS,
            messages.as_secs_f64() * 1e9 / (ACTORS * ROUNDS) as f64
        );
    });
}
