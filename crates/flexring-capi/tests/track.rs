//! #26 through the C ABI: `flexring_stream_track` on a record of int1 at 80 % of its
//! pressure (loads changing every three revolutions) brings `track.values[0]` to the truth;
//! the key's name, the saved state as JSON that starts the next stream, and the refusals.

use flexring::{Params, Preset};
use flexring_capi::*;
use std::ffi::{CStr, CString};
use std::ptr;

fn record() -> (Vec<f64>, f64) {
    let mut p = Params::preset(Preset::Int1);
    p.p0 *= 0.8;
    let loads = [1000.0, 2600.0, 1700.0, 3000.0];
    let (y, _) =
        flexring::sensor::record::varying_load_record(|_| p, &loads, 3, 30, |_| 60.0, 0.005, 9)
            .unwrap();
    (y, p.p0)
}

unsafe fn new_stream() -> *mut FlexringStream {
    let p = FlexringParams::from(Params::preset(Preset::Int1));
    let mut st = ptr::null_mut();
    assert_eq!(
        unsafe { flexring_stream_new(&p, 0, 10_000.0, 0.0, 0, 0, 0, 0.0, 0.0, &mut st) },
        FlexringStatus::Ok
    );
    st
}

#[test]
fn a_stream_tracks_the_pressure_and_saves_what_it_learned() {
    let (y, truth) = record();
    unsafe {
        let st = new_stream();
        let keys = CString::new("p0").unwrap();
        assert_eq!(
            flexring_stream_track(st, keys.as_ptr(), 0.0, ptr::null()),
            FlexringStatus::Ok
        );
        assert_eq!(CStr::from_ptr(flexring_stream_track_key(st, 0)), c"p0");
        assert!(flexring_stream_track_key(st, 1).is_null());
        let mut out = vec![FlexringRevolution::default(); 64];
        let mut n = 0usize;
        assert_eq!(
            flexring_stream_push(st, y.as_ptr(), y.len(), out.as_mut_ptr(), 64, &mut n),
            FlexringStatus::Ok
        );
        assert!(n >= 20, "{n}");
        let last = out[n - 1].track;
        assert_eq!(last.n, 1);
        assert!((last.values[0] - truth).abs() < 0.05 * truth, "{last:?}");
        assert!(last.std_errors[0] > 0.0);
        // The state: too small a buffer says how much it needs.
        let mut needed = 0usize;
        assert_eq!(
            flexring_stream_track_state(st, ptr::null_mut(), 0, &mut needed),
            FlexringStatus::BufferTooSmall
        );
        let mut buf = vec![0 as std::ffi::c_char; needed];
        assert_eq!(
            flexring_stream_track_state(st, buf.as_mut_ptr(), needed, &mut needed),
            FlexringStatus::Ok
        );
        // Pushing first, then tracking, is refused.
        assert_eq!(
            flexring_stream_track(st, keys.as_ptr(), 0.0, ptr::null()),
            FlexringStatus::InvalidArgument
        );
        flexring_stream_free(st);
        // The next trip starts from the state: its first revolution is near the truth.
        let next = new_stream();
        assert_eq!(
            flexring_stream_track(next, keys.as_ptr(), 0.0, buf.as_ptr()),
            FlexringStatus::Ok
        );
        flexring_stream_push(next, y.as_ptr(), y.len() / 3, out.as_mut_ptr(), 64, &mut n);
        assert!(n > 0);
        assert!((out[0].track.values[0] - truth).abs() < 0.05 * truth);
        // Refusals name what is wrong.
        let bad = CString::new("radius").unwrap();
        let other = new_stream();
        assert_eq!(
            flexring_stream_track(other, bad.as_ptr(), 0.0, ptr::null()),
            FlexringStatus::InvalidArgument
        );
        let msg = CStr::from_ptr(flexring_last_error_message()).to_string_lossy();
        assert!(msg.contains("radius"), "{msg}");
        let junk = CString::new("{}").unwrap();
        assert_eq!(
            flexring_stream_track(other, keys.as_ptr(), 0.0, junk.as_ptr()),
            FlexringStatus::InvalidArgument
        );
        // An untracked stream's revolutions have no keys.
        let (plain, mut m) = (new_stream(), 0usize);
        flexring_stream_push(plain, y.as_ptr(), y.len() / 3, out.as_mut_ptr(), 64, &mut m);
        assert!(m > 0 && out[0].track.n == 0);
        flexring_stream_free(next);
        flexring_stream_free(other);
        flexring_stream_free(plain);
    }
}
