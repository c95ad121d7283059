//! What an optimisation shows as it runs, to whoever watches: every QP of
//! the SQP method (for `hpopt run --dump-qp`, which writes them into a
//! result folder of their own), and every accepted iterate (for a live
//! view that animates the path). The solvers know only this trait; the
//! default watches nothing.

/// One QP of the SQP method: Clarabel's own JSON and the step's context.
#[derive(Debug, Clone, PartialEq)]
pub struct QpDump {
    /// 0, 1, … in the order solved.
    pub index: usize,
    /// The QP in Clarabel's JSON format.
    pub problem: Vec<u8>,
    /// The iteration, the point, the trust radius, the penalty, the rows.
    pub step: serde_json::Value,
}

/// Watches an optimisation.
pub trait Observer {
    /// Whether QPs should be formatted for [`Observer::qp`] (formatting costs time).
    fn wants_qps(&self) -> bool {
        false
    }
    /// A QP of the SQP method.
    fn qp(&mut self, _dump: QpDump) {}
    /// An accepted iterate: the variables and the objective there.
    fn iterate(&mut self, _x: &[f64], _objective: f64) {}
    /// Whether the run should stop now (a caller's Ctrl-C): the solvers
    /// look before every iteration and every evaluation of the L-BFGS
    /// path, and end with [`crate::optimise::Status::Interrupted`].
    fn stopped(&self) -> bool {
        false
    }
}

/// Watches nothing.
impl Observer for () {}

/// Watches nothing; stops once its flag is set (from another thread).
impl Observer for std::sync::atomic::AtomicBool {
    fn stopped(&self) -> bool {
        self.load(std::sync::atomic::Ordering::Relaxed)
    }
}

/// As the flag itself, for a flag shared with the thread that sets it.
impl Observer for &std::sync::atomic::AtomicBool {
    fn stopped(&self) -> bool {
        self.load(std::sync::atomic::Ordering::Relaxed)
    }
}

/// Keeps every QP (for writing them out afterwards).
#[derive(Debug, Default)]
pub struct QpRecorder {
    pub qps: Vec<QpDump>,
}

impl QpRecorder {
    /// The recorded QPs as files: `qp_NNNN.json` (the problem in
    /// Clarabel's JSON format) and `qp_NNNN_step.json` (the step taken).
    pub fn files(&self) -> Vec<(String, Vec<u8>)> {
        let mut files = Vec::with_capacity(2 * self.qps.len());
        for q in &self.qps {
            files.push((format!("qp_{:04}.json", q.index), q.problem.clone()));
            files.push((
                format!("qp_{:04}_step.json", q.index),
                q.step.to_string().into_bytes(),
            ));
        }
        files
    }
}

impl Observer for QpRecorder {
    fn wants_qps(&self) -> bool {
        true
    }
    fn qp(&mut self, dump: QpDump) {
        self.qps.push(dump);
    }
}
