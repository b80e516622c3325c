//! Peers in other processes and on other machines: the zenoh transport (feature `zenoh`).
//!
//! Each agent of a team spread over processes runs in its own process, with its own copy of
//! the tree and its own gateway; [`ZenohTransport`] carries the gateways' frames between them
//! over zenoh, and zenoh's liveliness tokens say who is alive (a process that dies, or whose
//! machine goes off the network, loses its token; its peers hear of it as of a dead agent).
//!
//! # Key expressions
//!
//! Everything of team `T` lives under `grove/T/`, so teams sharing a network never hear each
//! other (and zenoh access control can be written per team):
//!
//! | key | what |
//! | --- | --- |
//! | `grove/T/agent/TO/from/FROM/node/N` | a data frame from agent `FROM` to agent `TO`, for node `N` (its preorder index) |
//! | `grove/T/agent/TO/from/FROM/ack` | an acknowledgement from `FROM` to `TO` |
//! | `grove/T/alive/NAME/I` | liveliness token: agent `NAME` is alive, in its process incarnation `I` |
//! | `grove/T/done/NAME` | liveliness token: agent `NAME` saw the whole task done |
//! | `grove/T/world/...` | the simulated world's service (the `grove` program's `processes` module) |
//!
//! A frame's payload is [`codec::encode_frame`](super::codec::encode_frame) (bincode). Bytes
//! that do not decode, frames whose sender is not the agent their key names, and frames from
//! names not in the team's roster are dropped with a log line, never acted on.

mod zenoh;

pub use self::zenoh::{Presence, ZenohTransport};
pub use ::zenoh as engine;

use thiserror::Error;

/// Why the network could not be set up.
#[derive(Debug, Error)]
pub enum NetError {
    /// A team or agent name that cannot be part of a key expression.
    #[error("`{0}` cannot name a team or an agent on the network: use letters, digits, `_`, `-` and `.`")]
    BadName(String),
    /// The zenoh configuration could not be read or used.
    #[error("zenoh configuration: {0}")]
    Config(String),
    /// zenoh could not open a session or declare something.
    #[error("zenoh: {0}")]
    Zenoh(String),
    /// The agent is not on the team's roster.
    #[error("`{0}` is not an agent of the team")]
    NotOnRoster(String),
}

/// The agents of a team, in the order every process numbers them (an agent's index in the
/// roster is its [`AgentIx`](super::AgentIx) everywhere).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Roster {
    team: String,
    names: Vec<String>,
}

impl Roster {
    /// The roster of team `team` with these agents, in this order.
    pub fn new(team: &str, names: Vec<String>) -> Result<Roster, NetError> {
        check_name(team)?;
        for n in &names {
            check_name(n)?;
        }
        Ok(Roster {
            team: team.to_string(),
            names,
        })
    }

    /// The team's name.
    pub fn team(&self) -> &str {
        &self.team
    }

    /// The agents' names, in order.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// The index of agent `name`.
    pub fn index(&self, name: &str) -> Option<usize> {
        self.names.iter().position(|n| n == name)
    }

    /// The key expressions of this team.
    pub fn keys(&self) -> Keys {
        Keys {
            root: format!("grove/{}", self.team),
        }
    }
}

/// Whether `name` can be one chunk of a key expression.
pub fn check_name(name: &str) -> Result<(), NetError> {
    let ok = !name.is_empty()
        && name.len() <= 64
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '.'));
    if ok {
        Ok(())
    } else {
        Err(NetError::BadName(name.to_string()))
    }
}

/// The key expressions of one team (see the module docs).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Keys {
    root: String,
}

impl Keys {
    /// `grove/T`.
    pub fn root(&self) -> &str {
        &self.root
    }

    /// Where a data frame from `from` to `to` for node `node` is put.
    pub fn data(&self, to: &str, from: &str, node: u32) -> String {
        format!("{}/agent/{to}/from/{from}/node/{node}", self.root)
    }

    /// Where an acknowledgement from `from` to `to` is put.
    pub fn ack(&self, to: &str, from: &str) -> String {
        format!("{}/agent/{to}/from/{from}/ack", self.root)
    }

    /// Everything for agent `to`.
    pub fn inbox(&self, to: &str) -> String {
        format!("{}/agent/{to}/from/**", self.root)
    }

    /// The liveliness token of incarnation `incarnation` of agent `name` (one per process: a
    /// restarted agent's new token is told apart from its dead process's, whatever order the
    /// network brings the news in).
    pub fn alive(&self, name: &str, incarnation: &str) -> String {
        format!("{}/alive/{name}/{incarnation}", self.root)
    }

    /// Every agent's liveliness tokens (`alive/NAME/INCARNATION`).
    pub fn alive_all(&self) -> String {
        format!("{}/alive/*/*", self.root)
    }

    /// Reads a liveliness token's key: the agent's name and its incarnation.
    pub fn parse_alive<'k>(&self, key: &'k str) -> Option<(&'k str, &'k str)> {
        let rest = key
            .strip_prefix(self.root.as_str())?
            .strip_prefix("/alive/")?;
        let (name, incarnation) = rest.split_once('/')?;
        (!incarnation.contains('/')).then_some((name, incarnation))
    }

    /// Agent `name`'s token once it saw the task done.
    pub fn done(&self, name: &str) -> String {
        format!("{}/done/{name}", self.root)
    }

    /// A key under the world's service: `grove/T/world/REST`.
    pub fn world(&self, rest: &str) -> String {
        format!("{}/world/{rest}", self.root)
    }

    /// Reads a frame's key: the sender's name, and the node (`None` for an acknowledgement);
    /// `None` when the key is not a frame key of this team.
    pub fn parse_frame_key<'k>(&self, key: &'k str) -> Option<(&'k str, Option<u32>)> {
        let rest = key
            .strip_prefix(self.root.as_str())?
            .strip_prefix("/agent/")?;
        let (_to, rest) = rest.split_once("/from/")?;
        let (from, what) = rest.split_once('/')?;
        if what == "ack" {
            return Some((from, None));
        }
        let node = what.strip_prefix("node/")?.parse().ok()?;
        Some((from, Some(node)))
    }

    /// The last chunk of a liveliness key (the agent's name) under `prefix` (`done`).
    pub fn parse_token<'k>(&self, prefix: &str, key: &'k str) -> Option<&'k str> {
        key.strip_prefix(self.root.as_str())?
            .strip_prefix('/')?
            .strip_prefix(prefix)?
            .strip_prefix('/')
            .filter(|n| !n.contains('/'))
    }
}

/// Where the processes of a team meet, when no zenoh configuration file says otherwise.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Endpoints {
    /// Endpoints to listen on (`tcp/0.0.0.0:7447`); the world process usually.
    pub listen: Vec<String>,
    /// Endpoints to connect to (`tcp/192.168.1.10:7447`).
    pub connect: Vec<String>,
    /// How long to keep trying to connect before giving up (zenoh's default for a client:
    /// not at all).
    pub connect_timeout: Option<std::time::Duration>,
}

/// The zenoh configuration of one process: `file` when given (a zenoh JSON5 configuration:
/// endpoints, TLS, user/password; see README), else a client (or, with `listen` endpoints, a
/// router) with multicast scouting off. Endpoints given here are added to the file's.
pub fn config(
    file: Option<&std::path::Path>,
    endpoints: &Endpoints,
) -> Result<::zenoh::Config, NetError> {
    let mut config = match file {
        Some(path) => ::zenoh::Config::from_file(path)
            .map_err(|e| NetError::Config(format!("{}: {e}", path.display())))?,
        None => {
            let mut c = ::zenoh::Config::default();
            let mode = if endpoints.listen.is_empty() {
                "client"
            } else {
                "router"
            };
            set(&mut c, "mode", &format!("\"{mode}\""))?;
            set(&mut c, "scouting/multicast/enabled", "false")?;
            // A dead process is noticed within a second, not zenoh's default ten.
            set(&mut c, "transport/link/tx/lease", "1000")?;
            c
        }
    };
    if !endpoints.listen.is_empty() {
        set(
            &mut config,
            "listen/endpoints",
            &json_list(&endpoints.listen),
        )?;
    }
    if !endpoints.connect.is_empty() {
        set(
            &mut config,
            "connect/endpoints",
            &json_list(&endpoints.connect),
        )?;
    }
    if let Some(t) = endpoints.connect_timeout {
        set(
            &mut config,
            "connect/timeout_ms",
            &t.as_millis().to_string(),
        )?;
    }
    Ok(config)
}

fn set(config: &mut ::zenoh::Config, key: &str, value: &str) -> Result<(), NetError> {
    config
        .insert_json5(key, value)
        .map_err(|e| NetError::Config(format!("{key} = {value}: {e}")))
}

fn json_list(items: &[String]) -> String {
    let quoted: Vec<String> = items
        .iter()
        .map(|s| format!("\"{}\"", s.replace('\\', "\\\\").replace('"', "\\\"")))
        .collect();
    format!("[{}]", quoted.join(","))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_that_cannot_be_keys_are_refused() {
        assert!(check_name("robot-1.a_b").is_ok());
        for bad in ["", "a/b", "a*", "$x", "a b", "a?b", "a#"] {
            assert!(check_name(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn frame_keys_read_back() {
        let keys = Roster::new("tea", vec!["r1".into(), "r2".into()])
            .unwrap()
            .keys();
        assert_eq!(
            keys.parse_frame_key(&keys.data("r2", "r1", 17)),
            Some(("r1", Some(17)))
        );
        assert_eq!(
            keys.parse_frame_key(&keys.ack("r2", "r1")),
            Some(("r1", None))
        );
        assert_eq!(
            keys.parse_frame_key("grove/other/agent/r2/from/r1/ack"),
            None
        );
        assert_eq!(keys.parse_frame_key(&keys.world("state")), None);
        assert_eq!(
            keys.parse_alive(&keys.alive("r1", "7f")),
            Some(("r1", "7f"))
        );
        assert_eq!(keys.parse_alive(&keys.done("r1")), None);
        assert_eq!(keys.parse_token("done", &keys.done("r1")), Some("r1"));
        assert_eq!(keys.parse_token("done", &keys.alive("r1", "7f")), None);
    }

    #[test]
    fn a_default_config_is_a_client_or_a_router() {
        let c = config(
            None,
            &Endpoints {
                listen: vec!["tcp/127.0.0.1:0".into()],
                ..Endpoints::default()
            },
        )
        .unwrap();
        assert!(c.to_string().contains("router"));
        let missing = config(
            Some(std::path::Path::new("/no/such/file.json5")),
            &Endpoints::default(),
        );
        assert!(missing
            .unwrap_err()
            .to_string()
            .contains("/no/such/file.json5"));
    }
}
