//! Stop reasons in words, and the warning printed when a run stops on a limit before its target.

use crease::flow::{FlowReport, StopReason, Strength};

/// How far a curvature flow run got towards its target, in `[0, 1]`, when it has one (a
/// stopping time or the discrepancy rule's noise level).
pub fn flow_fraction(r: &FlowReport) -> Option<f64> {
    match r.options.strength {
        Strength::Discrepancy(_) => {
            let target = r.discrepancy_target?;
            let rms = r.steps.last().map_or(0.0, |s| s.rms_displacement);
            (target > 0.0).then(|| (rms / target).clamp(0.0, 1.0))
        }
        Strength::Time(t) => (t > 0.0).then(|| (r.time / t).clamp(0.0, 1.0)),
        Strength::Lambda(_) | Strength::Settle(_) => None,
    }
}

/// Why a curvature flow run stopped, in words.
pub fn flow_reason(r: &FlowReport) -> String {
    let o = &r.options;
    match r.stop_reason {
        StopReason::TimeReached => match o.strength {
            Strength::Time(t) => format!("reached the stopping time ({t} h⁴)"),
            _ => "reached the stopping time".into(),
        },
        StopReason::MaxSteps => format!("step limit ({}) reached", o.max_steps),
        StopReason::Converged => match (o.strength, r.settle) {
            (Strength::Settle(asked), Some(f)) => format!(
                "settled (energy fell by less than {f} over {} steps{})",
                crease::flow::curvature_flow::SETTLE_WINDOW,
                if f != asked {
                    ", the fraction for a curved surface"
                } else {
                    ""
                }
            ),
            _ => format!(
                "converged (energy fell by less than {} over {} steps)",
                o.tolerance, o.window
            ),
        },
        StopReason::WallClock => match o.wall_clock {
            Some(s) => format!("wall-clock limit ({s} s) reached"),
            None => "wall-clock limit reached".into(),
        },
        StopReason::Discrepancy => "reached the noise level".into(),
        StopReason::Stationary => "stationary (no step lowers the energy)".into(),
        StopReason::NothingToMove => "nothing to move (every vertex is held fixed)".into(),
        StopReason::Cancelled => "cancelled".into(),
    }
}

/// What the run was aiming at, for the warning.
fn target_words(r: &FlowReport) -> String {
    match r.options.strength {
        Strength::Discrepancy(f) => match r.discrepancy_target {
            Some(t) => format!(
                "the noise-level target (RMS displacement {:.3} h = {f} × noise estimate)",
                t
            ),
            None => "the noise-level target".into(),
        },
        Strength::Time(t) => format!("the stopping time {t} h⁴"),
        Strength::Lambda(_) => "a stationary state".into(),
        Strength::Settle(_) => "a settled energy".into(),
    }
}

/// The warning for a run that stopped on a limit (steps, wall clock) or stalled before its
/// target; `None` when it reached the target or was cancelled.
pub fn flow_warning(r: &FlowReport) -> Option<String> {
    let limit = matches!(
        (r.stop_reason, r.options.strength),
        (StopReason::MaxSteps | StopReason::WallClock, _)
            | (
                StopReason::Stationary | StopReason::Converged,
                Strength::Time(_) | Strength::Discrepancy(_)
            )
    );
    if !limit {
        return None;
    }
    let at = match flow_fraction(r) {
        Some(f) => format!(" at {:.0}% of", 100.0 * f),
        None => " before".into(),
    };
    let advice = match r.stop_reason {
        StopReason::MaxSteps => "; a larger --max-steps lets it go on",
        StopReason::WallClock => "; a larger --wall-clock lets it go on",
        _ => "",
    };
    Some(format!(
        "the flow stopped{at} {}: {}{advice}",
        target_words(r),
        flow_reason(r)
    ))
}

/// Why a curve flow stopped, in words.
pub fn curve_reason(reason: crease::curve::StopReason, max_steps: Option<usize>) -> String {
    use crease::curve::StopReason as S;
    match reason {
        S::TimeReached => "reached the stopping time".into(),
        S::Stationary => "stationary (the energy stopped changing)".into(),
        S::Discrepancy => "the RMS displacement from the input reached the noise estimate".into(),
        S::MaxSteps => match max_steps {
            Some(m) => format!("step limit ({m}) reached"),
            None => "step limit reached".into(),
        },
        S::Cancelled => "cancelled".into(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn words() {
        let m = crease::shapes::add_normal_noise(&crease::shapes::cube(3), 0.2, 1);
        let opts = crease::flow::FlowOptions {
            max_steps: 2,
            ..crease::flow::FlowOptions::paper()
        };
        let (_, r) = crease::flow::curvature_flow(&m, &opts, &mut |_| true).unwrap();
        assert_eq!(r.stop_reason, StopReason::MaxSteps);
        assert_eq!(flow_reason(&r), "step limit (2) reached");
        let w = flow_warning(&r).unwrap();
        assert!(
            w.contains("noise-level target") && w.contains("--max-steps"),
            "{w}"
        );
        let mut done = r.clone();
        done.stop_reason = StopReason::Discrepancy;
        assert_eq!(flow_reason(&done), "reached the noise level");
        assert!(flow_warning(&done).is_none());
    }
}
