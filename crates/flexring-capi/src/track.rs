//! Self-calibration of a stream: the tire keys it tracks while estimating (`flexring
//! estimate --track`, Python's `StreamEstimator(track=...)`).

use crate::error::{FlexringStatus, guard, invalid, non_null};
use crate::stream::FlexringStream;
use std::ffi::{CStr, CString, c_char};

// FlexringTrack's arrays hold the most keys a tracker follows.
const _: () = assert!(flexring::inverse::track::MAX_TRACK_KEYS == 6);

fn text<'a>(p: *const c_char, name: &str) -> Result<&'a str, (FlexringStatus, String)> {
    // SAFETY: the caller guarantees a NUL-terminated string (checked non-null before).
    unsafe { CStr::from_ptr(p) }.to_str().map_err(|_| {
        (
            FlexringStatus::InvalidArgument,
            format!("`{name}` is not UTF-8"),
        )
    })
}

/// Makes the stream track the tire keys `keys` (comma-separated, of `ei`, `k_w`, `k_v`,
/// `k_x`, `p0`, `k_t`, `e_t`, `t_t`; at most 6) while it estimates, with a memory of
/// `memory_revs` revolutions (≤ 0: the default, 50), starting from `state_json` (what
/// `flexring_stream_track_state` wrote on an earlier trip, the same keys; NULL: from the
/// stream's tire). Before any sample is pushed. Every revolution then carries its `track`;
/// its loads use the tracked tire.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn flexring_stream_track(
    stream: *mut FlexringStream,
    keys: *const c_char,
    memory_revs: f64,
    state_json: *const c_char,
) -> FlexringStatus {
    guard(|| {
        non_null(stream, "stream")?;
        non_null(keys, "keys")?;
        // SAFETY: checked non-null.
        let s = unsafe { &mut *stream };
        if s.stream.samples() > 0 {
            return Err((
                FlexringStatus::InvalidArgument,
                "flexring_stream_track: call it before the first push".into(),
            ));
        }
        let tracked =
            flexring::inverse::stream::track_keys(text(keys, "keys")?).map_err(invalid)?;
        let state = if state_json.is_null() {
            None
        } else {
            Some(
                serde_json::from_str(text(state_json, "state_json")?).map_err(|e| {
                    (
                        FlexringStatus::InvalidArgument,
                        format!("`state_json`: not a saved tracker state: {e}"),
                    )
                })?,
            )
        };
        let mut config = flexring::inverse::track::TrackConfig::default();
        if memory_revs > 0.0 || memory_revs.is_nan() {
            config.memory_revs = memory_revs;
        }
        let spec = flexring::inverse::stream::TrackSpec {
            keys: tracked.clone(),
            config,
            state,
        };
        let (p, cfg, sc) = s.made;
        let mut made =
            flexring::inverse::stream::StreamEstimator::with_tracking(&p, cfg, sc, &spec)
                .map_err(invalid)?;
        // A lateral channel given before stays.
        if let Some(channel) = s.lateral {
            made.set_lateral(channel).map_err(invalid)?;
        }
        s.stream = made;
        s.track_keys = tracked
            .iter()
            .map(|k| CString::new(*k).expect("no NUL in a key"))
            .collect();
        Ok(())
    })
}

/// The name of tracked key `k` (0-based, in the order given to `flexring_stream_track`: the
/// order of `FlexringTrack`'s values), or NULL when there is no such key. The text lives as
/// long as the stream.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn flexring_stream_track_key(
    stream: *const FlexringStream,
    k: u32,
) -> *const c_char {
    if stream.is_null() {
        return std::ptr::null();
    }
    // SAFETY: checked non-null; the caller's stream.
    let s = unsafe { &*stream };
    s.track_keys
        .get(k as usize)
        .map_or(std::ptr::null(), |c| c.as_ptr())
}

/// Writes what the tracker has learned, as JSON (NUL-terminated), into `buf` of `capacity`
/// bytes, and the bytes it needs (with the NUL) into `*needed`; `FLEXRING_STATUS_BUFFER_TOO_SMALL`
/// when they do not fit (call again with `*needed`). Give it to `flexring_stream_track` on the
/// next trip.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn flexring_stream_track_state(
    stream: *const FlexringStream,
    buf: *mut c_char,
    capacity: usize,
    needed: *mut usize,
) -> FlexringStatus {
    guard(|| {
        non_null(stream, "stream")?;
        non_null(needed, "needed")?;
        // SAFETY: checked non-null.
        let s = unsafe { &*stream };
        let state = s.stream.track_state().ok_or_else(|| {
            (
                FlexringStatus::InvalidArgument,
                "the stream does not track: flexring_stream_track first".to_string(),
            )
        })?;
        let json =
            serde_json::to_string(&state).map_err(|e| (FlexringStatus::Internal, e.to_string()))?;
        // SAFETY: checked non-null.
        unsafe { *needed = json.len() + 1 };
        if capacity < json.len() + 1 {
            return Err((
                FlexringStatus::BufferTooSmall,
                format!(
                    "`buf` holds {capacity} bytes, the state needs {}",
                    json.len() + 1
                ),
            ));
        }
        non_null(buf, "buf")?;
        // SAFETY: the caller guarantees `capacity` bytes at `buf`.
        unsafe {
            std::ptr::copy_nonoverlapping(json.as_ptr(), buf as *mut u8, json.len());
            *buf.add(json.len()) = 0;
        }
        Ok(())
    })
}
