//! The wire form of peer messages: how a [`PeerEnvelope`] becomes bytes for a transport that
//! crosses process boundaries (the zenoh transport, `runtime::net`), and back; and the same for
//! the gateways' [`Frame`]s, which carry them.
//!
//! bincode 2 (the design card's choice) through its serde layer, with the standard
//! configuration: compact, and every field of every message kept. bincode is no longer developed
//! (3.0 is an empty release); keeping it behind these two functions means a switch to postcard
//! touches this file alone.

use super::protocol::PeerEnvelope;
use super::transport::Frame;
use thiserror::Error;

/// Peer message bytes that could not be decoded.
#[derive(Debug, Error)]
#[error("a peer message could not be decoded: {0}")]
pub struct DecodeError(String);

/// Encodes a peer message for the wire.
pub fn encode(envelope: &PeerEnvelope) -> Vec<u8> {
    // Encoding into a Vec cannot fail for these types (no maps with unsupported keys, no
    // unsized sequences); should it ever, an empty message decodes to an error on the far side.
    bincode::serde::encode_to_vec(envelope, bincode::config::standard()).unwrap_or_default()
}

/// The most a decoded message may take: no peer message comes near it, and a garbled length
/// prefix cannot make the decoder allocate more (random bytes once asked for 127 PB).
pub const MAX_MESSAGE_BYTES: usize = 1 << 20;

/// Decodes a peer message from the wire; trailing bytes are an error, and so is a message that
/// would take more than [`MAX_MESSAGE_BYTES`].
pub fn decode(bytes: &[u8]) -> Result<PeerEnvelope, DecodeError> {
    let config = bincode::config::standard().with_limit::<MAX_MESSAGE_BYTES>();
    let (envelope, used) =
        bincode::serde::decode_from_slice(bytes, config).map_err(|e| DecodeError(e.to_string()))?;
    if used != bytes.len() {
        return Err(DecodeError(format!(
            "{} bytes left over after the message",
            bytes.len() - used
        )));
    }
    Ok(envelope)
}

/// The most bytes one decoded frame may claim: a length prefix in hostile bytes cannot make
/// the decoder allocate more than this.
pub const MAX_FRAME_BYTES: usize = 1 << 20;

/// Encodes a gateway frame (a peer message with its sequence number, or an acknowledgement)
/// for the wire: what a transport between processes sends.
pub fn encode_frame(frame: &Frame) -> Vec<u8> {
    // As in `encode`: cannot fail for these types; an empty frame is refused on the far side.
    bincode::serde::encode_to_vec(frame, bincode::config::standard()).unwrap_or_default()
}

/// Decodes a gateway frame from the wire; trailing bytes, and bytes that claim more than
/// [`MAX_FRAME_BYTES`], are an error (never a panic, whatever the bytes).
pub fn decode_frame(bytes: &[u8]) -> Result<Frame, DecodeError> {
    if bytes.len() > MAX_FRAME_BYTES {
        return Err(DecodeError(format!(
            "{} bytes is more than a frame may have ({MAX_FRAME_BYTES})",
            bytes.len()
        )));
    }
    let config = bincode::config::standard().with_limit::<MAX_FRAME_BYTES>();
    let (frame, used) =
        bincode::serde::decode_from_slice(bytes, config).map_err(|e| DecodeError(e.to_string()))?;
    if used != bytes.len() {
        return Err(DecodeError(format!(
            "{} bytes left over after the frame",
            bytes.len() - used
        )));
    }
    Ok(frame)
}

#[cfg(test)]
mod tests {
    use super::*;

    use crate::runtime::{AgentIx, PeerMsg, PeerSnapshot, ProposalVerdict, Stamp};
    use crate::task::NodeId;

    #[test]
    fn a_garbled_length_is_refused_not_allocated() {
        let envelope = PeerEnvelope {
            from: AgentIx(1),
            node: NodeId(4),
            msg: PeerMsg::Claim(Stamp {
                nanos: 7,
                agent: "robot1".into(),
            }),
        };
        let bytes = encode(&envelope);
        let at = bytes
            .windows(6)
            .position(|w| w == b"robot1")
            .expect("the name is in the bytes");
        assert_eq!(bytes[at - 1], 6, "the name's length precedes it");
        // The length becomes about 7 * 10^16 (varint: 0xFD, then a u64): without a limit the
        // decoder would try to allocate that much and abort the process.
        let mut garbled = bytes[..at - 1].to_vec();
        garbled.push(0xFD);
        garbled.extend_from_slice(&0x00FF_FFFF_FFFF_FFFFu64.to_le_bytes());
        garbled.extend_from_slice(&bytes[at..]);
        assert!(decode(&garbled).is_err());
    }

    #[test]
    fn every_peer_message_round_trips() {
        let stamp = Stamp {
            nanos: 12_500_000_000,
            agent: "robot1".into(),
        };
        let messages = vec![
            PeerMsg::Claim(stamp.clone()),
            PeerMsg::ClaimReply {
                stamp: stamp.clone(),
                verdict: crate::runtime::ClaimVerdict::Busy,
            },
            PeerMsg::Release(stamp.clone()),
            PeerMsg::Done,
            PeerMsg::Holding(true),
            PeerMsg::Propose {
                stamp: stamp.clone(),
                child: 2,
            },
            PeerMsg::ProposalReply {
                stamp: stamp.clone(),
                verdict: ProposalVerdict::Committed(1),
            },
            PeerMsg::Withdraw(stamp.clone()),
            PeerMsg::Committed(0),
            PeerMsg::SyncRequest,
            PeerMsg::SyncReply(PeerSnapshot {
                done: false,
                claim: Some(stamp),
                holding: true,
                proposal: None,
                committed: Some(3),
            }),
        ];
        for msg in messages {
            let env = PeerEnvelope {
                from: AgentIx(3),
                node: NodeId(41),
                msg,
            };
            let bytes = encode(&env);
            assert!(!bytes.is_empty());
            assert_eq!(decode(&bytes).unwrap(), env);
        }
    }

    #[test]
    fn garbage_is_an_error_not_a_panic() {
        assert!(decode(&[]).is_err());
        assert!(decode(&[0xff; 7]).is_err());
        let mut bytes = encode(&PeerEnvelope {
            from: AgentIx(0),
            node: NodeId(0),
            msg: PeerMsg::Done,
        });
        bytes.push(0);
        assert!(decode(&bytes)
            .unwrap_err()
            .to_string()
            .contains("left over"));
    }
    #[test]
    fn frames_round_trip() {
        let frames = vec![
            Frame::Ack {
                from: AgentIx(2),
                next: 99,
            },
            Frame::Data {
                from: AgentIx(1),
                seq: 7,
                node: NodeId(3),
                msg: PeerMsg::Claim(Stamp {
                    nanos: 5,
                    agent: "robot2".into(),
                }),
            },
        ];
        for f in frames {
            assert_eq!(decode_frame(&encode_frame(&f)).unwrap(), f);
        }
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(2000))]
        /// Fuzzing the decoder: any bytes decode to a frame or to an error, never a panic,
        /// and what decodes encodes and decodes back to the same frame.
        #[test]
        fn any_bytes_decode_or_fail_cleanly(bytes in proptest::collection::vec(proptest::prelude::any::<u8>(), 0..96)) {
            if let Ok(frame) = decode_frame(&bytes) {
                proptest::prop_assert_eq!(decode_frame(&encode_frame(&frame)).unwrap(), frame);
            }
        }

        /// A real frame with bytes flipped or cut decodes to some frame or an error, never a
        /// panic.
        #[test]
        fn mangled_frames_never_panic(seq in 0u64..1_000_000, flip in 0usize..64, bit in 0u8..8, cut in 0usize..64) {
            let frame = Frame::Data {
                from: AgentIx(1),
                seq,
                node: NodeId(12),
                msg: PeerMsg::SyncReply(PeerSnapshot {
                    done: true,
                    claim: Some(Stamp { nanos: seq, agent: "robot1".into() }),
                    holding: false,
                    proposal: None,
                    committed: Some(2),
                }),
            };
            let mut bytes = encode_frame(&frame);
            let i = flip % bytes.len();
            bytes[i] ^= 1 << bit;
            let _ = decode_frame(&bytes);
            bytes.truncate(cut % bytes.len());
            let _ = decode_frame(&bytes);
        }
    }
}
