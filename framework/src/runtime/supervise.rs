//! Restart limits, as OTP's supervisors have them: a supervisor restarts a failed child over
//! its kept state, but at most [`RestartLimit::max`] times within [`RestartLimit::within`];
//! one more failure means something is wrong that restarting will not fix, and the supervisor
//! gives up — an agent then fails to its team, and the team declares the agent dead.
//!
//! ```text
//!  team supervisor ── restarts an agent (its limit), else declares it dead
//!  └── agent ── restarts a node actor (its limit), else fails to the team
//!      └── node actors
//! ```

use std::collections::VecDeque;
use std::time::Duration;
use tokio::time::Instant;

/// How many restarts a supervisor allows in a period (virtual time in virtual runs).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RestartLimit {
    /// Restarts allowed within the period.
    pub max: u32,
    /// The period.
    pub within: Duration,
}

impl RestartLimit {
    /// An agent's limit for restarting its node actors: 20 within 5 s.
    pub const NODES: RestartLimit = RestartLimit {
        max: 20,
        within: Duration::from_secs(5),
    };
    /// The team's limit for restarting one agent: 3 within a minute.
    pub const AGENT: RestartLimit = RestartLimit {
        max: 3,
        within: Duration::from_secs(60),
    };
}

/// When a supervisor restarted its children lately.
#[derive(Clone, Debug, Default)]
pub(crate) struct RestartLog {
    times: VecDeque<Instant>,
}

impl RestartLog {
    /// Whether one more restart at `now` is within `limit`; records it if so.
    pub fn allow(&mut self, now: Instant, limit: &RestartLimit) -> bool {
        while self
            .times
            .front()
            .is_some_and(|t| now.duration_since(*t) >= limit.within)
        {
            self.times.pop_front();
        }
        if self.times.len() >= limit.max as usize {
            return false;
        }
        self.times.push_back(now);
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[tokio::test(start_paused = true)]
    async fn restarts_beyond_the_limit_are_refused_until_the_period_passes() {
        let limit = RestartLimit {
            max: 2,
            within: Duration::from_secs(10),
        };
        let mut log = RestartLog::default();
        let t0 = Instant::now();
        assert!(log.allow(t0, &limit));
        assert!(log.allow(t0, &limit));
        assert!(!log.allow(t0, &limit), "a third within the period");
        assert!(!log.allow(t0 + Duration::from_secs(9), &limit));
        assert!(
            log.allow(t0 + Duration::from_secs(10), &limit),
            "the first two expired"
        );
    }
}
