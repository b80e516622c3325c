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
    let router = engine::open(
        config(
            None,
            &Endpoints {
                listen: vec![endpoint.clone()],
                connect: vec![],
            },
        )
        .unwrap(),
    )
    .await
    .unwrap();
    let client = || {
        config(
            None,
            &Endpoints {
                listen: vec![],
                connect: vec![endpoint.clone()],
            },
        )
        .unwrap()
    };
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
