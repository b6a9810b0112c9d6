//! The serialised FMU state (`fmi2SerializeFMUstate`): the variable values, which were set
//! explicitly, the phase and time, and what brings the unit back to that time: the sensor's
//! last solved inputs and angle, or the estimator's inputs so far (replayed on reading).
//!
//! Layout, little-endian: `b"FLXFMU2\0"` (`FLXFMU1`: before the slip angle, refused by
//! name), kind (u8), phase (u8), start time, time (f64), the
//! count of values (u32), each value (a type tag u8, then f64 / i32 / u8 / u32 length and
//! UTF-8 bytes), one u8 per value for "set explicitly", then a u8 tag: 0 nothing, 1 the
//! sensor (five inputs: Fz, slip, speed, p0, slip angle; angle, time base: f64), 2 the estimator (step f64, count u64, four
//! f64 per step). Reads are bounded by the buffer and checked field by field.

use crate::error::{FmuError, Result};
use crate::unit::{Instance, OwnedParts, Phase, SensorReplay};
use crate::variables::{FmuKind, Value};
use crate::version::{FmiFunction, FmiVersion};

const MAGIC: &[u8; 8] = b"FLXFMU2\0";
/// The layout before the sensor's slip angle input.
const OLD_MAGIC: &[u8; 8] = b"FLXFMU1\0";

fn phase_code(p: Phase) -> u8 {
    match p {
        Phase::Instantiated => 0,
        Phase::Initialization => 1,
        Phase::StepComplete => 2,
        Phase::Terminated => 3,
        Phase::Failed => 4,
    }
}

/// The serialised state of `inst`; an error for an estimator that ran past
/// [`crate::unit::MAX_HISTORY_STEPS`] (naming the functions of the instance's FMI version).
pub fn serialize(inst: &Instance) -> Result<Vec<u8>> {
    let p = inst.parts();
    if p.history_full {
        let version = inst.version();
        return Err(FmuError::BadState {
            function: FmiFunction::DeserializeFmuState.name(version),
            reason: match version {
                FmiVersion::V2 => {
                    "the estimator ran more than 1048576 steps, whose inputs its serialised \
                     state would replay: it is too long to serialise (fmi2GetFMUstate and \
                     fmi2SetFMUstate still work)"
                }
                FmiVersion::V3 => {
                    "the estimator ran more than 1048576 steps, whose inputs its serialised \
                     state would replay: it is too long to serialise (fmi3GetFMUState and \
                     fmi3SetFMUState still work)"
                }
            },
        });
    }
    let mut b = Vec::with_capacity(256);
    b.extend_from_slice(MAGIC);
    b.push(match p.kind {
        FmuKind::Sensor => 0,
        FmuKind::Estimator => 1,
    });
    b.push(phase_code(p.phase));
    b.extend_from_slice(&p.start_time_s.to_le_bytes());
    b.extend_from_slice(&p.time_s.to_le_bytes());
    b.extend_from_slice(&(p.values.len() as u32).to_le_bytes());
    for v in p.values {
        match v {
            Value::Real(x) => {
                b.push(0);
                b.extend_from_slice(&x.to_le_bytes());
            }
            Value::Integer(x) => {
                b.push(1);
                b.extend_from_slice(&x.to_le_bytes());
            }
            Value::Boolean(x) => {
                b.push(2);
                b.push(*x as u8);
            }
            Value::String(s) => {
                b.push(3);
                b.extend_from_slice(&(s.len() as u32).to_le_bytes());
                b.extend_from_slice(s.as_bytes());
            }
        }
    }
    b.extend(p.explicit.iter().map(|e| *e as u8));
    match (p.sensor, p.history) {
        (Some(r), _) => {
            b.push(1);
            for x in r.solved.iter().chain(&[r.angle_base_rad, r.t_base_s]) {
                b.extend_from_slice(&x.to_le_bytes());
            }
        }
        (None, Some((h, history))) => {
            b.push(2);
            b.extend_from_slice(&h.to_le_bytes());
            b.extend_from_slice(&(history.len() as u64).to_le_bytes());
            for row in history {
                for x in row {
                    b.extend_from_slice(&x.to_le_bytes());
                }
            }
        }
        (None, None) => b.push(0),
    }
    Ok(b)
}

/// A bounded reader of the serialised bytes.
struct Reader<'a> {
    b: &'a [u8],
    at: usize,
    /// The deserialisation function its errors name.
    function: &'static str,
}

impl Reader<'_> {
    fn bad(&self, reason: &'static str) -> FmuError {
        FmuError::BadState {
            function: self.function,
            reason,
        }
    }
    fn short(&self) -> FmuError {
        self.bad("the state ends early")
    }
    fn take(&mut self, n: usize) -> Result<&[u8]> {
        let end = self.at.checked_add(n).ok_or_else(|| self.short())?;
        let s = self.b.get(self.at..end).ok_or_else(|| self.short())?;
        self.at = end;
        Ok(s)
    }
    fn u8(&mut self) -> Result<u8> {
        Ok(self.take(1)?[0])
    }
    fn arr<const N: usize>(&mut self) -> Result<[u8; N]> {
        let mut a = [0u8; N];
        a.copy_from_slice(self.take(N)?);
        Ok(a)
    }
    fn f64(&mut self) -> Result<f64> {
        Ok(f64::from_le_bytes(self.arr()?))
    }
}

/// Reads a state written by [`serialize`] and rebuilds the instance, whose messages name the
/// FMI 2 functions ([`deserialize_for`] for another version).
pub fn deserialize(bytes: &[u8]) -> Result<Instance> {
    deserialize_for(bytes, FmiVersion::V2)
}

/// Reads a state written by [`serialize`] and rebuilds the instance, for FMI `version`:
/// its errors and the instance's messages name that version's functions.
pub fn deserialize_for(bytes: &[u8], version: FmiVersion) -> Result<Instance> {
    let function = FmiFunction::DeserializeFmuState.name(version);
    let bad = |reason| FmuError::BadState { function, reason };
    let mut r = Reader {
        b: bytes,
        at: 0,
        function,
    };
    match r.take(8)? {
        m if m == MAGIC => {}
        m if m == OLD_MAGIC => {
            return Err(bad(
                "a state of an earlier flexring FMU (before the slip angle input): save it again \
                 with this one",
            ));
        }
        _ => return Err(bad("not a flexring FMU state")),
    }
    let kind = match r.u8()? {
        0 => FmuKind::Sensor,
        1 => FmuKind::Estimator,
        _ => return Err(bad("unknown FMU kind")),
    };
    let phase = match r.u8()? {
        0 => Phase::Instantiated,
        1 => Phase::Initialization,
        2 => Phase::StepComplete,
        3 => Phase::Terminated,
        4 => Phase::Failed,
        _ => return Err(bad("unknown phase")),
    };
    let start_time_s = r.f64()?;
    let time_s = r.f64()?;
    let n = u32::from_le_bytes(r.arr()?) as usize;
    if n > 4096 {
        return Err(bad("too many values"));
    }
    let mut values = Vec::with_capacity(n);
    for _ in 0..n {
        values.push(match r.u8()? {
            0 => Value::Real(r.f64()?),
            1 => Value::Integer(i32::from_le_bytes(r.arr()?)),
            2 => Value::Boolean(r.u8()? != 0),
            3 => {
                let len = u32::from_le_bytes(r.arr()?) as usize;
                let s =
                    std::str::from_utf8(r.take(len)?).map_err(|_| bad("a string is not UTF-8"))?;
                Value::String(s.to_string())
            }
            _ => return Err(bad("unknown value type")),
        });
    }
    let explicit = r.take(n)?.iter().map(|e| *e != 0).collect();
    let (mut sensor, mut history) = (None, None);
    match r.u8()? {
        0 => {}
        1 => {
            let mut x = [0.0; 7];
            for v in &mut x {
                *v = r.f64()?;
            }
            sensor = Some(SensorReplay {
                solved: [x[0], x[1], x[2], x[3], x[4]],
                angle_base_rad: x[5],
                t_base_s: x[6],
            });
        }
        2 => {
            let h = r.f64()?;
            let count = u64::from_le_bytes(r.arr()?);
            // Bounded by what the buffer holds: 32 bytes a step.
            if count > ((bytes.len() - r.at) / 32) as u64 {
                return Err(r.short());
            }
            let mut rows = Vec::with_capacity(count as usize);
            for _ in 0..count {
                rows.push([r.f64()?, r.f64()?, r.f64()?, r.f64()?]);
            }
            history = Some((h, rows));
        }
        _ => return Err(bad("unknown unit tag")),
    }
    if r.at != bytes.len() {
        return Err(bad("trailing bytes after the state"));
    }
    Instance::from_parts(
        OwnedParts {
            kind,
            values,
            explicit,
            phase,
            start_time_s,
            time_s,
            sensor,
            history,
        },
        version,
    )
}
