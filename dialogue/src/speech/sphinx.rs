//! A small safe face over PocketSphinx's C API (Debian's `libpocketsphinx-dev`, the
//! 5prealpha API), declared here with the installed headers' signatures.
//!
//! The `pocketsphinx` crate's bindings are for the older 0.8 API, and its segment and N-best
//! iterators hand out an item only after advancing it in place (the last one freed), so they
//! cannot be used for per-word scores; its `-sys` crate is kept only to link the library
//! (found with pkg-config). Each unsafe call here is on a decoder this module made and owns,
//! with C strings it made and keeps alive across the call.

// Linked for its build script's pkg-config link lines; its declarations are not used.
extern crate pocketsphinx_sys;

use std::ffi::{c_char, c_int, CStr, CString};

#[allow(non_camel_case_types)]
#[repr(C)]
struct cmd_ln_t {
    _private: [u8; 0],
}
#[allow(non_camel_case_types)]
#[repr(C)]
struct arg_t {
    _private: [u8; 0],
}
#[allow(non_camel_case_types)]
#[repr(C)]
struct ps_decoder_t {
    _private: [u8; 0],
}
#[allow(non_camel_case_types)]
#[repr(C)]
struct ps_seg_t {
    _private: [u8; 0],
}

extern "C" {
    fn cmd_ln_parse_r(
        inout: *mut cmd_ln_t,
        defn: *const arg_t,
        argc: i32,
        argv: *const *const c_char,
        strict: i32,
    ) -> *mut cmd_ln_t;
    fn cmd_ln_free_r(config: *mut cmd_ln_t) -> c_int;
    fn ps_args() -> *const arg_t;
    fn ps_init(config: *mut cmd_ln_t) -> *mut ps_decoder_t;
    fn ps_free(ps: *mut ps_decoder_t) -> c_int;
    fn ps_start_utt(ps: *mut ps_decoder_t) -> c_int;
    fn ps_process_raw(
        ps: *mut ps_decoder_t,
        data: *const i16,
        n_samples: usize,
        no_search: c_int,
        full_utt: c_int,
    ) -> c_int;
    fn ps_end_utt(ps: *mut ps_decoder_t) -> c_int;
    fn ps_get_hyp(ps: *mut ps_decoder_t, out_best_score: *mut i32) -> *const c_char;
    fn ps_get_prob(ps: *mut ps_decoder_t) -> i32;
    fn ps_get_n_frames(ps: *mut ps_decoder_t) -> c_int;
    fn ps_seg_iter(ps: *mut ps_decoder_t) -> *mut ps_seg_t;
    fn ps_seg_next(seg: *mut ps_seg_t) -> *mut ps_seg_t;
    fn ps_seg_word(seg: *mut ps_seg_t) -> *const c_char;
    fn ps_seg_frames(seg: *mut ps_seg_t, out_sf: *mut c_int, out_ef: *mut c_int);
    fn ps_seg_prob(
        seg: *mut ps_seg_t,
        out_ascr: *mut i32,
        out_lscr: *mut i32,
        out_lback: *mut i32,
    ) -> i32;
    fn ps_seg_free(seg: *mut ps_seg_t);
    fn ps_set_jsgf_string(
        ps: *mut ps_decoder_t,
        name: *const c_char,
        jsgf_string: *const c_char,
    ) -> c_int;
    fn ps_set_search(ps: *mut ps_decoder_t, name: *const c_char) -> c_int;
}

/// One word of the best path as PocketSphinx reports it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(super) struct RawSegment {
    pub word: String,
    pub start: i32,
    pub end: i32,
    pub ascr: i32,
    pub posterior: i32,
}

/// A PocketSphinx decoder (not `Send`: it holds raw pointers and is not thread-safe).
pub(super) struct Decoder {
    raw: *mut ps_decoder_t,
}

impl Decoder {
    /// A decoder configured by command-line style `args` (`-hmm DIR -dict FILE …`); `None`
    /// when PocketSphinx refuses the configuration or cannot load what it names.
    pub fn new(args: &[&str]) -> Result<Decoder, String> {
        let owned: Vec<CString> = args
            .iter()
            .map(|a| CString::new(*a).map_err(|_| format!("the argument {a:?} holds a NUL byte")))
            .collect::<Result<_, _>>()?;
        let argv: Vec<*const c_char> = owned.iter().map(|c| c.as_ptr()).collect();
        let argc = i32::try_from(argv.len()).map_err(|_| "too many arguments".to_string())?;
        // SAFETY: `argv` points at `argc` NUL-terminated strings alive for the call
        // (sphinxbase copies the values it keeps); `ps_args()` is the static definition table.
        let config =
            unsafe { cmd_ln_parse_r(std::ptr::null_mut(), ps_args(), argc, argv.as_ptr(), 1) };
        if config.is_null() {
            return Err("it refused its configuration".into());
        }
        // SAFETY: `config` is a valid configuration; `ps_init` takes its own reference, so
        // ours is released either way.
        let raw = unsafe {
            let raw = ps_init(config);
            cmd_ln_free_r(config);
            raw
        };
        if raw.is_null() {
            return Err("it could not load the model with the grammar".into());
        }
        Ok(Decoder { raw })
    }

    /// Decodes one whole utterance of 16-bit samples; `Err` names the step that failed.
    pub fn decode(&self, samples: &[i16]) -> Result<(), &'static str> {
        // SAFETY: `self.raw` is a live decoder; `samples` is valid for `len` reads.
        unsafe {
            if ps_start_utt(self.raw) < 0 {
                return Err("start an utterance");
            }
            if ps_process_raw(self.raw, samples.as_ptr(), samples.len(), 0, 1) < 0 {
                let _ = ps_end_utt(self.raw);
                return Err("process the audio");
            }
            if ps_end_utt(self.raw) < 0 {
                return Err("end the utterance");
            }
        }
        Ok(())
    }

    /// Adds (or replaces) the search `name` held to the JSGF grammar `jsgf` and makes it the
    /// one the next utterances are decoded with; `Err` says why PocketSphinx refused it.
    pub fn use_jsgf(&self, name: &str, jsgf: &str) -> Result<(), String> {
        let c_name =
            CString::new(name).map_err(|_| format!("the search name {name:?} holds a NUL byte"))?;
        let c_jsgf = CString::new(jsgf).map_err(|_| "the grammar holds a NUL byte".to_string())?;
        // SAFETY: a live decoder; both strings are NUL-terminated and alive for the calls
        // (PocketSphinx copies what it keeps).
        unsafe {
            if ps_set_jsgf_string(self.raw, c_name.as_ptr(), c_jsgf.as_ptr()) < 0 {
                return Err(format!("it refused the grammar of the search `{name}`"));
            }
            if ps_set_search(self.raw, c_name.as_ptr()) < 0 {
                return Err(format!("it could not switch to the search `{name}`"));
            }
        }
        Ok(())
    }

    /// The best hypothesis of the last utterance and its path score.
    pub fn hyp(&self) -> Option<(String, i32)> {
        let mut score = 0;
        // SAFETY: a live decoder; the string it returns is owned by the decoder and copied
        // before any other call.
        let text = unsafe { ps_get_hyp(self.raw, &mut score) };
        if text.is_null() {
            return None;
        }
        let text = unsafe { CStr::from_ptr(text) }
            .to_string_lossy()
            .into_owned();
        Some((text, score))
    }

    /// The posterior probability of the last hypothesis (log, base 1.0001).
    pub fn prob(&self) -> i32 {
        // SAFETY: a live decoder.
        unsafe { ps_get_prob(self.raw) }
    }

    /// The frames of the last utterance.
    pub fn n_frames(&self) -> i32 {
        // SAFETY: a live decoder.
        unsafe { ps_get_n_frames(self.raw) }
    }

    /// The words of the last hypothesis's best path, each read before the iterator moves on
    /// (`ps_seg_next` advances in place and frees the iterator at the end).
    pub fn segments(&self) -> Vec<RawSegment> {
        let mut out = Vec::new();
        // SAFETY: a live decoder; every segment is read while it is current, and the iterator
        // is freed by `ps_seg_next` at its end or here when left early.
        unsafe {
            let mut seg = ps_seg_iter(self.raw);
            while !seg.is_null() {
                let word = ps_seg_word(seg);
                let word = if word.is_null() {
                    String::new()
                } else {
                    CStr::from_ptr(word).to_string_lossy().into_owned()
                };
                let (mut start, mut end) = (0, 0);
                ps_seg_frames(seg, &mut start, &mut end);
                let (mut ascr, mut lscr, mut lback) = (0, 0, 0);
                let posterior = ps_seg_prob(seg, &mut ascr, &mut lscr, &mut lback);
                out.push(RawSegment {
                    word,
                    start,
                    end,
                    ascr,
                    posterior,
                });
                if out.len() > 100_000 {
                    ps_seg_free(seg);
                    break;
                }
                seg = ps_seg_next(seg);
            }
        }
        out
    }
}

impl Drop for Decoder {
    fn drop(&mut self) {
        // SAFETY: the decoder is ours and freed once.
        unsafe {
            ps_free(self.raw);
        }
    }
}
