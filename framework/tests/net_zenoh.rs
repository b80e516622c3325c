//! The zenoh transport between processes (feature `zenoh`), here with every session in one
//! test process on loopback: frames reach their agent, liveliness says who is alive, and
//! nothing from another team or malformed on the wire is ever acted on.
#![cfg(feature = "zenoh")]

use grove_framework::runtime::codec::encode_frame;
use grove_framework::runtime::net::{config, engine, Endpoints, Roster, ZenohTransport};
use grove_framework::runtime::{AgentIx, Frame, Inbox, PeerMsg, PeerTransport};
use grove_framework::task::NodeId;
use std::sync::{Arc, Mutex};
use std::time::Duration;

/// What an agent's gateway would have been told.
#[derive(Default)]
struct Heard {
    frames: Mutex<Vec<Frame>>,
    peers: Mutex<Vec<(AgentIx, bool)>>,
}

impl Inbox for Heard {
    fn frame(&self, frame: Frame) {
        self.frames.lock().unwrap().push(frame);
    }
    fn peer(&self, peer: AgentIx, alive: bool) {
        self.peers.lock().unwrap().push((peer, alive));
    }
}

fn port() -> u16 {
    std::net::TcpListener::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port()
}

/// Waits (up to ten seconds) until `cond` holds.
async fn until(mut cond: impl FnMut() -> bool) -> bool {
    for _ in 0..500 {
        if cond() {
            return true;
        }
        tokio::time::sleep(Duration::from_millis(20)).await;
    }
    false
}

/// A zenoh router listening on `endpoint`, configured from `file` (or defaults).
async fn router(file: Option<&std::path::Path>, endpoint: &str) -> engine::Session {
    let endpoints = Endpoints {
        listen: vec![endpoint.to_string()],
        ..Endpoints::default()
    };
    engine::open(config(file, &endpoints).unwrap())
        .await
        .unwrap()
}

/// The configuration of a client of the router on `endpoint`, from `file` (or defaults).
fn client_of(file: Option<&std::path::Path>, endpoint: &str) -> engine::Config {
    let endpoints = Endpoints {
        connect: vec![endpoint.to_string()],
        ..Endpoints::default()
    };
    config(file, &endpoints).unwrap()
}

fn data(from: u16, seq: u64) -> Frame {
    Frame::Data {
        from: AgentIx(from),
        seq,
        node: NodeId(3),
        msg: PeerMsg::Done,
    }
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn frames_and_liveliness_cross_and_strangers_are_not_heard() {
    let endpoint = format!("tcp/127.0.0.1:{}", port());
    let router = router(None, &endpoint).await;
    let client = || client_of(None, &endpoint);
    let names = vec!["robot1".to_string(), "robot2".to_string()];
    let tea = Roster::new("tea", names.clone()).unwrap();
    let other = Roster::new("other", names).unwrap();
    let a = ZenohTransport::open(client(), tea.clone(), Some("robot1"))
        .await
        .unwrap();
    let heard = Arc::new(Heard::default());
    a.attach(AgentIx(0), heard.clone());
    // Another team on the same network, with the same agent names.
    let stranger = ZenohTransport::open(client(), other, Some("robot2"))
        .await
        .unwrap();
    let b = ZenohTransport::open(client(), tea, Some("robot2"))
        .await
        .unwrap();
    assert!(
        until(|| heard.peers.lock().unwrap().contains(&(AgentIx(1), true))).await,
        "robot1 hears robot2 join"
    );

    b.send(AgentIx(0), data(1, 0));
    assert!(
        until(|| heard.frames.lock().unwrap().len() == 1).await,
        "the frame arrives"
    );
    assert_eq!(heard.frames.lock().unwrap()[0], data(1, 0));

    // The stranger's frames go to its own team's keys: never heard here.
    stranger.send(AgentIx(0), data(1, 1));
    // Garbage on a real frame key, a frame whose sender is not its key's, and a sender not on
    // the roster: all dropped.
    let raw = engine::open(client()).await.unwrap();
    raw.put("grove/tea/agent/robot1/from/robot2/node/3", vec![0xffu8; 9])
        .await
        .unwrap();
    raw.put(
        "grove/tea/agent/robot1/from/robot2/node/3",
        encode_frame(&data(0, 5)),
    )
    .await
    .unwrap();
    raw.put(
        "grove/tea/agent/robot1/from/robot9/node/3",
        encode_frame(&data(1, 6)),
    )
    .await
    .unwrap();
    raw.put(
        "grove/tea/agent/robot1/from/robot2/node/4",
        encode_frame(&data(1, 7)),
    )
    .await
    .unwrap();
    assert!(until(|| a.dropped() == 4).await, "dropped {}", a.dropped());
    // A frame sent after all of them arrives, and nothing else did.
    b.send(AgentIx(0), data(1, 2));
    assert!(until(|| heard.frames.lock().unwrap().len() == 2).await);
    assert_eq!(*heard.frames.lock().unwrap(), vec![data(1, 0), data(1, 2)]);
    assert_eq!(
        a.presence()
            .borrow()
            .alive
            .iter()
            .cloned()
            .collect::<Vec<_>>(),
        vec!["robot1".to_string(), "robot2".to_string()]
    );

    // robot2's process goes: robot1 hears it die.
    b.close().await;
    assert!(
        until(|| heard.peers.lock().unwrap().contains(&(AgentIx(1), false))).await,
        "robot1 hears robot2 leave"
    );
    stranger.close().await;
    a.close().await;
    let _ = raw.close().await;
    let _ = router.close().await;
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn an_agent_not_on_the_roster_cannot_open() {
    let endpoint = format!("tcp/127.0.0.1:{}", port());
    let c = config(
        None,
        &Endpoints {
            listen: vec![endpoint],
            connect: vec![],
            ..Endpoints::default()
        },
    )
    .unwrap();
    let roster = Roster::new("tea", vec!["robot1".into()]).unwrap();
    let err = ZenohTransport::open(c, roster, Some("robot7"))
        .await
        .err()
        .expect("refused");
    assert!(err.to_string().contains("robot7"));
}

/// Writes a zenoh configuration file for the credentials test.
fn write_config(dir: &std::path::Path, name: &str, mode: &str, auth: &str) -> std::path::PathBuf {
    let path = dir.join(name);
    let text = format!(
        "{{ mode: \"{mode}\", scouting: {{ multicast: {{ enabled: false }} }}, \
         transport: {{ auth: {{ usrpwd: {{ {auth} }} }} }} }}"
    );
    std::fs::write(&path, text).unwrap();
    path
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn wrong_credentials_cannot_join_the_team() {
    let dir = std::env::temp_dir().join(format!("grove-net-zenoh-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let users = dir.join("users.txt");
    std::fs::write(&users, "robot1:tea-secret\nrobot2:tea-secret\n").unwrap();
    let router_file = write_config(
        &dir,
        "router.json5",
        "router",
        &format!("dictionary_file: \"{}\"", users.display()),
    );
    let endpoint = format!("tcp/127.0.0.1:{}", port());
    let router = router(Some(&router_file), &endpoint).await;
    let client = |file: &std::path::Path| client_of(Some(file), &endpoint);
    let roster = Roster::new("tea", vec!["robot1".into(), "robot2".into()]).unwrap();
    let good = write_config(
        &dir,
        "good.json5",
        "client",
        "user: \"robot1\", password: \"tea-secret\"",
    );
    let bad = write_config(
        &dir,
        "bad.json5",
        "client",
        "user: \"robot2\", password: \"guess\"",
    );
    let a = ZenohTransport::open(client(&good), roster.clone(), Some("robot1"))
        .await
        .expect("the right password joins");
    let intruder = ZenohTransport::open(client(&bad), roster, Some("robot2")).await;
    assert!(intruder.is_err(), "a wrong password must not connect");
    // And robot1 never heard of a robot2.
    tokio::time::sleep(Duration::from_millis(300)).await;
    assert!(!a.presence().borrow().alive.contains("robot2"));
    a.close().await;
    let _ = router.close().await;
    let _ = std::fs::remove_dir_all(&dir);
}

/// Answers every claim with a reply at once (what a peer's gateway and leaf do, minus the
/// actors), and counts what arrives.
struct Echo {
    me: u16,
    back: Mutex<Option<Arc<dyn PeerTransport>>>,
    got: std::sync::atomic::AtomicU64,
    replies: tokio::sync::mpsc::UnboundedSender<()>,
}

impl Inbox for Echo {
    fn frame(&self, frame: Frame) {
        self.got.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        if let Frame::Data {
            from,
            seq,
            node,
            msg,
        } = frame
        {
            match msg {
                PeerMsg::Claim(stamp) => {
                    if let Some(t) = self.back.lock().unwrap().as_ref() {
                        t.send(
                            from,
                            Frame::Data {
                                from: AgentIx(self.me),
                                seq,
                                node,
                                msg: PeerMsg::ClaimReply {
                                    stamp,
                                    verdict: grove_framework::runtime::ClaimVerdict::Ack,
                                },
                            },
                        );
                    }
                }
                PeerMsg::ClaimReply { .. } => {
                    let _ = self.replies.send(());
                }
                _ => {}
            }
        }
    }
    fn peer(&self, _: AgentIx, _: bool) {}
}

fn claim(seq: u64) -> Frame {
    Frame::Data {
        from: AgentIx(0),
        seq,
        node: NodeId(7),
        msg: PeerMsg::Claim(grove_framework::runtime::Stamp {
            nanos: seq,
            agent: "robot1".into(),
        }),
    }
}

/// Claim round trips (claim sent to reply back) and one-way throughput over `a` to `b`.
async fn measure(
    label: &str,
    a: Arc<dyn PeerTransport>,
    b: Arc<dyn PeerTransport>,
    ready: impl std::future::Future<Output = ()>,
) {
    let (tx_a, mut rx_a) = tokio::sync::mpsc::unbounded_channel();
    let (tx_b, _rx_b) = tokio::sync::mpsc::unbounded_channel();
    let ea = Arc::new(Echo {
        me: 0,
        back: Mutex::new(Some(a.clone())),
        got: Default::default(),
        replies: tx_a,
    });
    let eb = Arc::new(Echo {
        me: 1,
        back: Mutex::new(Some(b.clone())),
        got: Default::default(),
        replies: tx_b,
    });
    a.attach(AgentIx(0), ea.clone());
    b.attach(AgentIx(1), eb.clone());
    a.join(AgentIx(0));
    b.join(AgentIx(1));
    ready.await;
    let mut rtts = Vec::new();
    for i in 0..2_000u64 {
        let t0 = std::time::Instant::now();
        a.send(AgentIx(1), claim(i));
        rx_a.recv().await.unwrap();
        rtts.push(t0.elapsed().as_secs_f64() * 1e6);
    }
    rtts.sort_by(f64::total_cmp);
    let n = 100_000u64;
    let before = eb.got.load(std::sync::atomic::Ordering::Relaxed);
    let t0 = std::time::Instant::now();
    for i in 0..n {
        a.send(
            AgentIx(1),
            Frame::Ack {
                from: AgentIx(0),
                next: i,
            },
        );
    }
    // Until all arrived, or none for a second (a lost frame is the gateway's to resend).
    let (mut last, mut last_t) = (before, t0.elapsed());
    loop {
        let got = eb.got.load(std::sync::atomic::Ordering::Relaxed);
        if got >= before + n {
            last_t = t0.elapsed();
            last = got;
            break;
        }
        if got != last {
            (last, last_t) = (got, t0.elapsed());
        } else if t0.elapsed() - last_t > Duration::from_secs(1) {
            break;
        }
        tokio::task::yield_now().await;
    }
    let delivered = last - before;
    println!(
        "{label}: claim round trip median {:.1} µs, p99 {:.1} µs; {:.0} frames/s one way \
         ({delivered} of {n} delivered)",
        rtts[rtts.len() / 2],
        rtts[rtts.len() * 99 / 100],
        delivered as f64 / last_t.as_secs_f64()
    );
}

/// `cargo test -p grove-framework --features zenoh --test net_zenoh -- --ignored --nocapture
/// bench` (the test profile: dependencies at opt-level 2): the figures in README ("A team on
/// two machines").
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
#[ignore = "a benchmark: run by hand"]
async fn bench_claim_latency_and_throughput() {
    let local = grove_framework::runtime::LocalNetwork::new(
        2,
        None,
        grove_framework::runtime::LinkFaults::default(),
    );
    measure("in-process LocalNetwork", local.clone(), local, async {}).await;
    let endpoint = format!("tcp/127.0.0.1:{}", port());
    let router = router(None, &endpoint).await;
    let client = || client_of(None, &endpoint);
    let roster = Roster::new("bench", vec!["robot1".into(), "robot2".into()]).unwrap();
    let a = ZenohTransport::open(client(), roster.clone(), Some("robot1"))
        .await
        .unwrap();
    let b = ZenohTransport::open(client(), roster, Some("robot2"))
        .await
        .unwrap();
    let a2 = a.clone();
    measure(
        "zenoh over loopback (two clients, one router)",
        a.clone(),
        b.clone(),
        async move {
            a2.wait_for(Duration::from_secs(10), |p| p.alive.len() == 2)
                .await;
        },
    )
    .await;
    a.close().await;
    b.close().await;
    let _ = router.close().await;
}
