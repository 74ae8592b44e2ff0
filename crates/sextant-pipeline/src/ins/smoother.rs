//! The smoother's passes of a GNSS/INS run.
//!
//! The forward pass stores every sample's nominal state and the filter's smoother nodes: in
//! memory, or (`smoother_store = "file"`) in files of a private scratch folder
//! (`crate::atomic::ScratchDir`, removed at the end and on SIGINT/SIGTERM). The backward
//! Rauch–Tung–Striebel pass turns the nodes into smoothed corrections, 8(23 + 3N) bytes per
//! node, kept in the same store ([`super::span_store`]); a last pass applies them to the
//! stored samples — between two nodes the correction and its covariance are blended linearly
//! in time — and writes the output: the smoothed mounting correction is moved into the body
//! frame, as the filter moves its own ([`NominalState::mounting_rebased`]), so that the
//! attitude written is the vehicle's, and its σ is the vehicle attitude's, folded as the filter
//! folds it ([`sextant::fusion::ins::AttitudeCovariance`]: the smoothed covariance of ψ and of
//! the mounting error, with their cross term). With the file store the memory used does not
//! grow with the log (`crates/sextant-cli/tests/memory_growth.rs` and `bench/memory.sh`
//! measure it).

use nalgebra::Vector3;
use sextant::attitude::Euler321;
use sextant::estimate::rts::{smooth, MemoryStore, RtsStore, SmoothedNode, TempFileStore};
use sextant::estimate::RtsNode;
use sextant::fusion::ins::{GnssIns, NominalState, BA, BG, POS, VEL};

use super::config::{Settings, SmootherStore};
use super::errors::{ErrorTable, TrajectoryErrors};
use super::output::{output_position, Decimator, NavWriter, RowFlags, RowSigmas};
use super::run::Job;
use super::sample_store::{SampleStore, StoredSample};
use super::sources;
use super::span_store::{AttitudeBlock, SmoothedSpan, SpanStore};
use super::track::TrackCollector;
use super::truth::{pose_from, TruthCursor};
use crate::atomic::{Outputs, ScratchDir};

enum NodeStore<const N: usize> {
    Memory(MemoryStore<N>),
    File(TempFileStore<N>),
}

impl<const N: usize> NodeStore<N> {
    fn push(&mut self, node: &RtsNode<N>) -> anyhow::Result<()> {
        match self {
            Self::Memory(s) => s.push(node)?,
            Self::File(s) => s.push(node)?,
        }
        Ok(())
    }
}

/// What the forward pass keeps for the smoother: the filter's nodes and every sample.
pub(super) struct Recorder<const N: usize> {
    nodes: NodeStore<N>,
    samples: SampleStore,
    spans: SpanStore<N>,
    /// The private folder of a file store (dropped after it, which removes the folder).
    _scratch: Option<ScratchDir>,
}

impl<const N: usize> Recorder<N> {
    /// An empty recorder keeping its nodes in `store`.
    pub(super) fn new(store: SmootherStore) -> anyhow::Result<Self> {
        let scratch = match store {
            SmootherStore::Memory => None,
            SmootherStore::File => Some(ScratchDir::new()?),
        };
        Ok(Self {
            nodes: match &scratch {
                None => NodeStore::Memory(MemoryStore::<N>::new()),
                Some(dir) => NodeStore::File(TempFileStore::<N>::in_dir(dir.path())?),
            },
            samples: match &scratch {
                None => SampleStore::memory(),
                Some(dir) => SampleStore::in_dir(dir.path())?,
            },
            spans: match &scratch {
                None => SpanStore::memory(),
                Some(dir) => SpanStore::in_dir(dir.path())?,
            },
            _scratch: scratch,
        })
    }

    /// Keeps the sample at `t_s`.
    pub(super) fn push_sample(
        &mut self,
        t_s: f64,
        state: NominalState,
        flags: RowFlags,
    ) -> anyhow::Result<()> {
        self.samples.push(StoredSample { t_s, state, flags })
    }

    /// Keeps the nodes the filter has finished.
    pub(super) fn take_nodes(&mut self, ekf: &mut GnssIns<N>) -> anyhow::Result<()> {
        while let Some((node, _)) = ekf.take_node_with_state() {
            self.nodes.push(&node)?;
        }
        Ok(())
    }

    /// The backward pass and the output pass (to `job.output`, with the smoothed track added to
    /// `track`); the error table when the job has a reference.
    pub(super) fn smooth(
        mut self,
        ekf: &mut GnssIns<N>,
        job: &Job,
        settings: &Settings,
        track: Option<&mut TrackCollector>,
        outs: &mut Outputs,
    ) -> anyhow::Result<Option<ErrorTable>> {
        if let Some((node, _)) = ekf.finish_node() {
            self.nodes.push(&node)?;
        }
        backward(ekf, &mut self.nodes, &mut self.spans)?;
        let truth = sources::open_truth(job.truth.as_ref())?.map(TruthCursor::new);
        let spans = self.spans.reader()?;
        smoothed_output(job, settings, &mut self.samples, spans, truth, track, outs)
    }
}

/// The last pass: smoothed corrections applied to the stored samples, written out.
fn smoothed_output<const N: usize>(
    job: &Job,
    settings: &Settings,
    samples: &mut SampleStore,
    mut spans: super::span_store::SpanReader<'_, N>,
    mut truth: Option<TruthCursor>,
    mut track: Option<&mut TrackCollector>,
    outs: &mut Outputs,
) -> anyhow::Result<Option<ErrorTable>> {
    let point = settings.output_point;
    let mut nav = NavWriter::create(&job.output, point)?;
    let mut errors = TrajectoryErrors::new();
    let mut decimate = Decimator::new(job.rate_hz);
    // The span at or before the sample (the first one before the first node) and the next.
    let mut span = spans.next_span()?;
    let mut next = spans.next_span()?;
    samples.for_each(|s| {
        let t = s.t_s;
        let flags = s.flags;
        while let Some(n) = next.filter(|n| n.t_s <= t) {
            span = Some(n);
            next = spans.next_span()?;
        }
        let smoothed = match &span {
            Some(sp) if flags.aligned && t >= sp.t_s => {
                let w = if sp.t_next_s > sp.t_s {
                    ((t - sp.t_s) / (sp.t_next_s - sp.t_s)).min(1.0)
                } else {
                    0.0
                };
                let dx = sp.dx + (sp.e_next - sp.dx) * w;
                let next_sigma = next.as_ref().map_or(sp.sigma, |n| n.sigma);
                let var = sp.sigma.component_mul(&sp.sigma) * (1.0 - w)
                    + next_sigma.component_mul(&next_sigma) * w;
                let attitude = next
                    .as_ref()
                    .map_or(sp.attitude, |n| sp.attitude.blend(&n.attitude, w));
                // The smoothed mounting correction moved into the body frame, as the filter
                // does at each covariance step: the attitude written is the vehicle's.
                let st = GnssIns::<N>::inject(&s.state, &dx);
                Some((
                    st.mounting_rebased().map_or(st, |(v, _)| v),
                    var.map(f64::sqrt),
                    attitude,
                ))
            }
            _ => None,
        };
        if let Some((st, _, _)) = &smoothed {
            if let Some(tc) = truth.as_mut() {
                if let Some(r) = tc.at(t)? {
                    let e = Euler321::from_quat(&st.q_nb);
                    errors.push(&pose_from(st, &e, point, t), &r, flags.gnss_outage);
                }
            }
            if let Some(tr) = track.as_deref_mut() {
                let (la, lo, al) = output_position(st, point);
                tr.push(t, la, lo, al, t > 1e8);
            }
        }
        if decimate.due(t) {
            match &smoothed {
                Some((st, sig, attitude)) => {
                    let block = |i: usize| Vector3::new(sig[i], sig[i + 1], sig[i + 2]);
                    let sigmas = RowSigmas {
                        pos_ned_m: block(POS),
                        vel_ned_m_s: block(VEL),
                        att_rpy_rad: attitude.covariance().vehicle_sigmas(&st.q_nb).1,
                        gyro_bias_rad_s: block(BG),
                        accel_bias_m_s2: block(BA),
                    };
                    nav.write(t, Some(st), &sigmas, flags)?
                }
                None => nav.write(t, None, &RowSigmas::unknown(), flags)?,
            }
        }
        Ok(())
    })?;
    outs.push(nav.finish()?);
    Ok(truth.map(|_| errors.table()))
}

/// The backward RTS pass over the stored nodes, into `spans` as compact spans (last first);
/// `ekf` gives the blocks of the attitude and mounting errors.
fn backward<const N: usize>(
    ekf: &GnssIns<N>,
    store: &mut NodeStore<N>,
    spans: &mut SpanStore<N>,
) -> anyhow::Result<()> {
    let mut stored = Ok(());
    let mut collect = |k: usize, s: &SmoothedNode<N>| {
        let span = SmoothedSpan {
            t_s: s.t_s,
            t_next_s: s.t_next_s,
            dx: s.dx_smoothed,
            e_next: s.e_next,
            sigma: s.p_smoothed.diagonal().map(|v| v.max(0.0).sqrt()),
            attitude: AttitudeBlock::new(&ekf.attitude_covariance(&s.p_smoothed)),
        };
        if stored.is_ok() {
            stored = spans.push(k, span);
        }
    };
    match store {
        NodeStore::Memory(s) => smooth(s, &mut collect)?,
        NodeStore::File(s) => smooth(s, &mut collect)?,
    }
    stored
}
