//! The runtime: how a team carries a task out, with no central scheduler.
//!
//! # The picture
//!
//! Every agent holds its own copy of the tree, and every node of every copy is an actor:
//!
//! ```text
//!   agent robot1 (supervisor, owns the arm)        agent robot2
//!   ├── THEN []                    <── peers ──>    ├── THEN []
//!   │   ├── (PLACE cup) [0]        <── peers ──>    │   ├── (PLACE cup) [0]
//!   │   └── AND [1]                <── peers ──>    │   └── AND [1]
//!   │       ├── (PLACE sugar) [1,0]<── peers ──>    │       ├── (PLACE sugar) [1,0]
//!   │       └── (PLACE tea) [1,1]  <── peers ──>    │       └── (PLACE tea) [1,1]
//! ```
//!
//! - **Activation level** spreads top-down as explicit state (not a decaying number): a goal
//!   node tells each child whether it is active, by its [`GoalRule`] — THEN its first
//!   unfinished child, AND all unfinished children, OR all until the team commits to one.
//! - **Activation potential** spreads bottom-up: when its arm is free, an agent asks its root for
//!   the best leaf; active goal nodes ask their active children, each leaf answers with its
//!   agent's potential for it (the [`Behaviour`]'s fitness, computed against the world as it is
//!   now), and the best offer climbs back to the agent.
//! - **Peers** settle who does what. Before a leaf starts, its agent commits every undecided OR
//!   above it with the team (the commitment protocol), then claims the leaf from its peers with a
//!   stamp (virtual time, agent name): the earliest claim wins, the loser's agent lowers its
//!   activation for that leaf (it will not bid for it while the claim stands) and moves on. A
//!   finished leaf is marked done on every agent.
//! - **Holds** (WHILE): a HOLD leaf's agent picks its object up, reports `holding` and stays
//!   working, taking no other leaf, until its WHILE (on its own agent, once any agent finished
//!   the action) tells it the hold may end. WHILE activates its action only once some agent
//!   holds, so from then on its potential is its action's. *Hold admission* keeps the holds
//!   under way to one chain of nested WHILEs, and keeps an agent off a hold whose action would
//!   then have nobody able left; with more agents than WHILEs nest deep (`Team::check`), no
//!   team ends up with every free arm holding.
//! - **Supervision**, as OTP does it ([`RestartLimit`]):
//!
//!   ```text
//!   team supervisor ── restarts a failed agent over its kept state (3 times a minute), else
//!   │                  declares it dead; kills and late joins on schedule; ends the run when
//!   │                  every living agent saw the task done, or nobody can make progress
//!   └── agent ── restarts a failed node actor over its kept state (20 times in 5 s), else
//!       │        fails to the team
//!       ├── node actors (one per tree node)
//!       └── gateway: the agent's one path to its peers
//!   ```
//!
//!   A restarted node actor resynchronises with its neighbours and peers; what the agent told a
//!   leaf that died before hearing it (`holding`, the behaviour's end) is said again.
//! - **Peers that die or join**: the transport says who is alive ([`PeerTransport`],
//!   [`Inbox::peer`]). A dead peer is left out of every claim and commitment still open, its
//!   claims and holds are forgotten (a leaf it was doing is free again, or done when the world
//!   shows it done), and the agents it was needed by carry on. A peer that joins late asks its
//!   peers what they know and is asked in every agreement still open.
//! - **Lossy links**: each agent's gateway numbers its messages per link, resends them until
//!   acknowledged and drops duplicates, so the node protocol sees every message once, in order,
//!   whatever the transport does ([`LinkFaults`] loses and repeats them on purpose).
//! - **No silent stall**: when no living agent can make progress (each idle or holding, no
//!   message moving for a while), the run ends with a [`Stall`] naming the first leaf nobody
//!   can do and why, instead of waiting for its time limit.
//!
//! Everything is event-driven: no loop polls, nothing sleeps but the arm's motions, and an idle
//! team costs nothing.
//!
//! # Example
//!
//! ```
//! use grove_framework::runtime::{
//!     Act, Behaviour, BehaviourBook, Body, BoxFuture, IdealBody, Outcome, Team,
//! };
//! use grove_framework::runtime::{GoalRule, GoalView, RuleBook};
//! use grove_framework::task::{GoalKind, Leaf};
//! use std::sync::Arc;
//!
//! /// A behaviour that takes one virtual second.
//! struct Tap;
//! impl Behaviour for Tap {
//!     fn potential(&self, _: &Leaf, _: &dyn Body) -> f64 { 1.0 }
//!     fn perform(&self, _: Act) -> BoxFuture<'static, Outcome> {
//!         Box::pin(async { tokio::time::sleep(std::time::Duration::from_secs(1)).await; Outcome::Done })
//!     }
//! }
//!
//! /// AND, written here as a user-defined rule.
//! struct All;
//! impl GoalRule for All {
//!     fn activate(&self, v: &GoalView<'_>, active: &mut [bool]) {
//!         for (a, c) in active.iter_mut().zip(v.children) { *a = !c.done; }
//!     }
//!     fn done(&self, v: &GoalView<'_>) -> bool { v.children.iter().all(|c| c.done) }
//! }
//!
//! # tokio::runtime::Builder::new_current_thread().enable_all().start_paused(true).build().unwrap().block_on(async {
//! let rules = RuleBook::new().with(GoalKind::And, Arc::new(All));
//! let team = Team::new(rules, BehaviourBook::new(Arc::new(Tap)))
//!     .member("robot1", Arc::new(IdealBody::new(|_: &str| 1.0)))
//!     .member("robot2", Arc::new(IdealBody::new(|_: &str| 1.0)));
//! let tree = grove_framework::parse("(AND (TAP a) (TAP b) (TAP c) (TAP d))").unwrap();
//! let report = team.run(&tree).await.unwrap();
//! assert!(report.completed);
//! assert_eq!(report.makespan, 2.0); // two agents, four one-second leaves
//! # });
//! ```

pub mod ability;
mod agent;
mod behaviour;
pub mod codec;
mod context;
mod gateway;
mod holds;
pub mod human;
mod ideal;
mod node;
mod offers;
mod protocol;
mod record;
pub mod recovery;
mod rules;
mod supervise;
mod supervisor;
mod team;
mod transport;

pub use behaviour::{
    Act, Behaviour, BehaviourBook, Body, BodyError, BoxFuture, Capability, Failure, Outcome,
};
pub use gateway::LinkStats;
pub use ideal::IdealBody;
pub use node::MAX_ATTEMPTS;
pub use protocol::{
    AgentIx, AgentMsg, ClaimVerdict, GoalMsg, LeafMsg, NodeMsg, Offer, PeerEnvelope, PeerMsg,
    PeerSnapshot, ProposalVerdict, Stamp,
};
pub use record::{Clock, Listener, Recorder};

pub use recovery::{AttemptWatch, FaultWatch, Recovery, Resolver, Settlement, Speaker, Talk, Then};
pub use rules::{ChildStatus, GoalRule, GoalView, RuleBook};
pub use supervise::RestartLimit;
pub use supervisor::Stall;
pub use team::{
    block_on_realtime, block_on_virtual, Fault, Linger, Member, RunError, RunReport, Team,
};
pub use transport::{Delays, Frame, Inbox, LinkFaults, LocalNetwork, PeerTransport};

#[cfg(feature = "zenoh")]
pub mod net;
