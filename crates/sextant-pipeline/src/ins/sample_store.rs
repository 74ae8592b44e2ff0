//! Where the smoother keeps the forward pass's samples until its output pass reads them, in
//! time order: a `Vec` in memory, or a file of packed records in the run's private scratch
//! folder (one write buffer and one read buffer in memory, whatever the length of the log).

use std::fs::File;
use std::io::{BufReader, BufWriter, Read, Write};
use std::path::{Path, PathBuf};

use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use sextant::earth::Lla;
use sextant::fusion::ins::aiding::AIDING_STATES;
use sextant::fusion::ins::{AidingStates, NominalState, StateLayout};

use super::output::{AidingFlags, PartFlags, RowFlags};

/// One stored sample of the forward pass, for the smoother's output pass.
pub(super) struct StoredSample {
    pub(super) t_s: f64,
    pub(super) state: NominalState,
    pub(super) flags: RowFlags,
}

/// Values of one packed sample: t_s, state time, latitude, longitude, height, velocity (3),
/// quaternion (4), gyro and accelerometer bias, scale factors, lever arm, mounting (3 each),
/// the aiding states, and the flag bits.
const VALUES: usize = 1 + 1 + 3 + 3 + 4 + 6 * 3 + AIDING_STATES + 1;

/// First value of the aiding states.
const AIDING_AT: usize = 12 + 6 * 3;

/// Buffer of the file's writer and reader, bytes.
const BUFFER_BYTES: usize = 1 << 20;

/// The samples of a forward pass.
pub(super) enum SampleStore {
    Memory(Vec<StoredSample>),
    File {
        writer: BufWriter<File>,
        path: PathBuf,
        layout: Option<StateLayout>,
        len: usize,
    },
}

/// The little-endian `f64` values of a stored record, in order (the stores write each value
/// with `to_le_bytes`).
pub(super) fn le_f64s(bytes: &[u8]) -> impl Iterator<Item = f64> + '_ {
    bytes.chunks_exact(8).map(|b| {
        let mut a = [0u8; 8];
        a.copy_from_slice(b);
        f64::from_le_bytes(a)
    })
}

/// Creates the new file `path`, readable and writable by its owner only (mode 0600), for
/// reading and writing.
pub(super) fn create_private(path: &Path) -> anyhow::Result<File> {
    let mut options = std::fs::OpenOptions::new();
    options.read(true).write(true).create_new(true);
    #[cfg(unix)]
    {
        use std::os::unix::fs::OpenOptionsExt;
        options.mode(0o600);
    }
    options
        .open(path)
        .map_err(|e| anyhow::anyhow!("creating {}: {e}", path.display()))
}

/// The flags of [`RowFlags::bits`] (bit i: column i of [`RowFlags::columns`]).
fn flags_of(bits: u32) -> RowFlags {
    let b = |i: u32| bits & (1 << i) != 0;
    let part = |i: u32| PartFlags {
        used: b(i),
        down_weighted: b(i + 1),
        rejected: b(i + 2),
    };
    RowFlags {
        aligned: b(0),
        gnss_used: b(1),
        gnss_rejected: b(2),
        gnss_outage: b(3),
        zupt: b(4),
        is_static: b(5),
        heading_observable: b(6),
        gnss_pos: PartFlags {
            used: b(7),
            down_weighted: b(8),
            rejected: b(9),
        },
        gnss_vel: PartFlags {
            used: b(10),
            down_weighted: b(11),
            rejected: b(12),
        },
        aiding: AidingFlags {
            odometer: part(13),
            airspeed: part(16),
            dvl: part(19),
            baro: part(22),
        },
        gnss_spoofing_suspected: b(25),
        gnss_jamming: b(26),
    }
}

fn pack(s: &StoredSample) -> [f64; VALUES] {
    let st = &s.state;
    let q = st.q_nb.quaternion();
    let mut v = [0.0; VALUES];
    v[0] = s.t_s;
    v[1] = st.t_s;
    v[2] = st.lla.lat_rad();
    v[3] = st.lla.lon_rad();
    v[4] = st.lla.alt_m();
    v[5..8].copy_from_slice(st.v_ned_m_s.as_slice());
    v[8..12].copy_from_slice(&[q.w, q.i, q.j, q.k]);
    for (k, x) in [
        &st.gyro_bias_rad_s,
        &st.accel_bias_m_s2,
        &st.gyro_scale,
        &st.accel_scale,
        &st.lever_arm_b_m,
        &st.mounting_rad,
    ]
    .iter()
    .enumerate()
    {
        v[12 + 3 * k..15 + 3 * k].copy_from_slice(x.as_slice());
    }
    v[AIDING_AT..AIDING_AT + AIDING_STATES].copy_from_slice(&st.aiding.to_array());
    v[VALUES - 1] = f64::from(s.flags.bits());
    v
}

fn unpack(v: &[f64; VALUES], layout: StateLayout) -> anyhow::Result<StoredSample> {
    let vec3 = |k: usize| Vector3::new(v[k], v[k + 1], v[k + 2]);
    let flags = flags_of(v[VALUES - 1] as u32);
    // A sample before alignment carries no position (its row is written without one).
    let lla = Lla::new(v[2], v[3], v[4]).or_else(|_| Lla::new(0.0, 0.0, 0.0))?;
    let state = NominalState {
        t_s: v[1],
        lla,
        v_ned_m_s: vec3(5),
        q_nb: UnitQuaternion::new_unchecked(Quaternion::new(v[8], v[9], v[10], v[11])),
        gyro_bias_rad_s: vec3(12),
        accel_bias_m_s2: vec3(15),
        gyro_scale: vec3(18),
        accel_scale: vec3(21),
        lever_arm_b_m: vec3(24),
        mounting_rad: vec3(27),
        // The receiver clock (tight coupling) is in no output row, so it is not stored.
        clock: Default::default(),
        aiding: AidingStates::from_array(&std::array::from_fn(|i| v[AIDING_AT + i])),
        layout,
    };
    Ok(StoredSample {
        t_s: v[0],
        state,
        flags,
    })
}

impl SampleStore {
    /// A store in memory.
    pub(super) fn memory() -> Self {
        Self::Memory(Vec::new())
    }

    /// A store in the file `samples.bin` of the private folder `dir`.
    pub(super) fn in_dir(dir: &Path) -> anyhow::Result<Self> {
        let path = dir.join("samples.bin");
        let file = create_private(&path)?;
        Ok(Self::File {
            writer: BufWriter::with_capacity(BUFFER_BYTES, file),
            path,
            layout: None,
            len: 0,
        })
    }

    /// Keeps one sample.
    pub(super) fn push(&mut self, s: StoredSample) -> anyhow::Result<()> {
        match self {
            Self::Memory(v) => v.push(s),
            Self::File {
                writer,
                path,
                layout,
                len,
            } => {
                layout.get_or_insert(s.state.layout);
                for x in pack(&s) {
                    writer
                        .write_all(&x.to_le_bytes())
                        .map_err(|e| anyhow::anyhow!("writing {}: {e}", path.display()))?;
                }
                *len += 1;
            }
        }
        Ok(())
    }

    /// Calls `f` on every sample in the order pushed.
    pub(super) fn for_each(
        &mut self,
        mut f: impl FnMut(&StoredSample) -> anyhow::Result<()>,
    ) -> anyhow::Result<()> {
        match self {
            Self::Memory(v) => v.iter().try_for_each(f),
            Self::File {
                writer,
                path,
                layout,
                len,
            } => {
                let io = |e: std::io::Error| anyhow::anyhow!("reading {}: {e}", path.display());
                writer.flush().map_err(io)?;
                let file = File::open(&*path).map_err(io)?;
                let mut reader = BufReader::with_capacity(BUFFER_BYTES, file);
                let Some(layout) = *layout else {
                    return Ok(()); // nothing pushed
                };
                let mut bytes = [0u8; VALUES * 8];
                let mut values = [0.0; VALUES];
                for _ in 0..*len {
                    reader.read_exact(&mut bytes).map_err(io)?;
                    for (v, x) in values.iter_mut().zip(le_f64s(&bytes)) {
                        *v = x;
                    }
                    f(&unpack(&values, layout)?)?;
                }
                Ok(())
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn samples_come_back_from_the_file_bit_for_bit() {
        let dir = tempfile::tempdir().unwrap();
        let layout = StateLayout {
            n: 18,
            gyro_scale: None,
            accel_scale: None,
            lever_arm: Some(15),
            mounting: None,
            gnss_error: None,
            clock: None,
            aiding: None,
        };
        let mut state = NominalState::new(
            12.5,
            Lla::new(0.83, -2.1, 410.25).unwrap(),
            Vector3::new(1.0, -2.0, 0.1),
            UnitQuaternion::from_euler_angles(0.1, -0.2, 2.9),
            layout,
        );
        state.gyro_bias_rad_s = Vector3::new(1e-5, -2e-5, 3e-7);
        state.lever_arm_b_m = Vector3::new(0.5, 0.0, -1.2);
        let flags = RowFlags {
            aligned: true,
            gnss_pos: PartFlags {
                rejected: true,
                ..PartFlags::default()
            },
            gnss_vel: PartFlags {
                used: true,
                down_weighted: true,
                ..PartFlags::default()
            },
            ..RowFlags::default()
        };
        let mut store = SampleStore::in_dir(dir.path()).unwrap();
        for k in 0..3 {
            store
                .push(StoredSample {
                    t_s: k as f64,
                    state,
                    flags,
                })
                .unwrap();
        }
        let mut back = Vec::new();
        store
            .for_each(|s| {
                back.push((s.t_s, s.state, s.flags));
                Ok(())
            })
            .unwrap();
        assert_eq!(back.len(), 3);
        for (k, (t, st, f)) in back.into_iter().enumerate() {
            assert_eq!(t, k as f64);
            assert_eq!(st, state);
            assert_eq!(f, flags);
        }
    }
}
