//! Joint angles from a quantising encoder: (7E) of docs/model.md §7.7
//! (measured in docs/robustness.md §1.2).
//!
//! An encoder of `b` bits per turn reports `q_m = tick · round(q / tick)`,
//! `tick = 2π / 2^b`: the true angle lies in the cell
//! `[q_m − tick/2, q_m + tick/2]`, and the reading moves in steps of one
//! tick, which the barrier (15) turns into torque steps. The estimate
//! advances the previous one by the trapezoidal integral of the measured
//! joint velocities and keeps it inside the measured cell:
//!
//! `q̂_k = clamp(q̂_{k−1} + h (q̇_{k−1} + q̇_k)/2, q_m − tick/2, q_m + tick/2)`,
//! `q̂_0 = q_m`, `h` the time since the previous step.
//!
//! Between two readings it moves with the velocity; where the integral
//! leaves the cell (an error in the start value, or in the velocity) the
//! cell holds it back, and at a cell boundary the reading tells where the
//! angle is. The estimate and the true angle share a cell, so
//! `|q̂ − q| ≤ tick`, while the reading alone is within `tick/2`.

use nalgebra::Vector3;

/// The joint encoders the measured angles come from (FMI `encoder.quantize`,
/// `encoder.bits`: named and defaulted as the plant's).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EncoderParams {
    /// The measured angles are quantised (else exact, and used as they are).
    pub quantize: bool,
    /// Resolution, bits per turn.
    pub bits: u32,
}

impl Default for EncoderParams {
    /// Baxter's 14-bit encoders, read as exact angles.
    fn default() -> Self {
        EncoderParams { quantize: false, bits: kinematics::BAXTER_ENCODER_BITS }
    }
}

/// The estimate at this step from the previous estimate and velocity, the
/// measured velocity `qd` and angle `measured`, `h` after the previous step
/// (see the module documentation); a zero `tick` (exact angles) gives
/// `measured`.
pub fn estimate(
    previous: &Vector3<f64>,
    previous_qd: &Vector3<f64>,
    qd: &Vector3<f64>,
    measured: &Vector3<f64>,
    h: f64,
    tick: f64,
) -> Vector3<f64> {
    let predicted = previous + 0.5 * h * (previous_qd + qd);
    Vector3::from_fn(|j, _| predicted[j].clamp(measured[j] - 0.5 * tick, measured[j] + 0.5 * tick))
}

#[cfg(test)]
mod tests {
    use super::*;
    use kinematics::encoder_tick;

    fn quantize(q: f64, tick: f64) -> f64 {
        (q / tick).round() * tick
    }

    #[test]
    fn a_zero_tick_passes_the_angles_through() {
        let m = Vector3::new(0.3, -1.2, 2.0);
        let e = estimate(&Vector3::zeros(), &Vector3::repeat(5.0), &Vector3::repeat(-3.0), &m, 1e-3, 0.0);
        assert_eq!(e, m);
    }

    /// Along a smooth motion with exact velocities the estimate shares the
    /// true angle's cell at every step, is far closer to it than the reading
    /// once the angle has crossed a cell boundary, and its steps are smooth.
    #[test]
    fn tracks_a_smooth_motion_inside_the_cell() {
        let (h, t14) = (1e-3, encoder_tick(14));
        let q = |t: f64| 0.4 * (2.0 * t).sin() + 0.1 * t;
        let qd = |t: f64| 0.8 * (2.0 * t).cos() + 0.1;
        let m0 = quantize(q(0.0), t14);
        let mut est = Vector3::repeat(m0);
        let (mut worst_after, mut worst_reading, mut worst_jump, mut worst_reading_jump) =
            (0.0f64, 0.0f64, 0.0f64, 0.0f64);
        let (mut last_est, mut last_reading) = (m0, m0);
        for k in 1..4000 {
            let t = k as f64 * h;
            let m = quantize(q(t), t14);
            est = estimate(&est, &Vector3::repeat(qd(t - h)), &Vector3::repeat(qd(t)), &Vector3::repeat(m), h, t14);
            assert!((est[0] - q(t)).abs() <= t14 + 1e-15, "outside the cell at t = {t}");
            if t > 0.1 {
                worst_after = worst_after.max((est[0] - q(t)).abs());
                worst_reading = worst_reading.max((m - q(t)).abs());
                // Second differences: the estimate's against the reading's.
                worst_jump = worst_jump.max((est[0] - last_est - qd(t) * h).abs());
                worst_reading_jump = worst_reading_jump.max((m - last_reading - qd(t) * h).abs());
            }
            (last_est, last_reading) = (est[0], m);
        }
        assert!(worst_reading > 0.45 * t14, "the reading's error reaches half a tick");
        assert!(worst_after < 0.05 * t14, "estimate error {worst_after:e}, tick {t14:e}");
        assert!(
            worst_jump < 0.05 * worst_reading_jump,
            "estimate steps {worst_jump:e}, reading steps {worst_reading_jump:e}"
        );
    }

    /// A wrong start value or a biased velocity is held to the cell.
    #[test]
    fn a_velocity_bias_stays_within_the_cell() {
        let (h, t12) = (1e-3, encoder_tick(12));
        let q = |t: f64| 0.2 * t;
        let mut est = Vector3::repeat(quantize(q(0.0), t12) + 0.5 * t12);
        for k in 1..5000 {
            let t = k as f64 * h;
            let biased = Vector3::repeat(0.2 + 0.01);
            est = estimate(&est, &biased, &biased, &Vector3::repeat(quantize(q(t), t12)), h, t12);
            assert!((est[0] - q(t)).abs() <= t12 + 1e-15);
        }
    }
}
