//! The controller's estimate of the flight from its sensors: position, velocity, rotation
//! phase and rate, and the precession phase.
//!
//! Why this estimator: the vehicle's translational state is slow (drift of a few cm/s, a
//! precession of about 0.45 Hz) while the sensors that see it (GNSS, barometer) are slow
//! and noisy, so each axis gets a two-state constant-velocity Kalman filter (position and
//! velocity; white-acceleration process noise), which weighs GNSS position, GNSS velocity and
//! barometric altitude by their stated noise. The rotation is fast (about 12.5 rev/s) and
//! seen directly by the gyro and the magnetometer, so its phase is a complementary filter:
//! integrate the gyro's rate, pull towards the magnetometer heading. An EKF over the full
//! attitude would add little here, because nothing in the guidance laws needs more than the
//! rotation phase and the horizontal velocity.
//!
//! The precession phase is the direction of the precession circle's velocity: the estimated
//! horizontal velocity averaged over about one revolution (a first-order low-pass of time
//! constant 1 / rotation rate, which removes the once-per-revolution wobble of the tracked
//! point) minus its slow mean (time constant `SLOW_TAU_S`, the drift, which includes the
//! wind). With perfect sensing the same averaging runs on the exact velocity.

use crate::kinematics::Vec3;
use crate::sensors::Measurements;

/// Time constant of the slow mean of the horizontal velocity (s): a few precession cycles.
pub const SLOW_TAU_S: f64 = 4.0;

/// White-acceleration spectral density of the translational filter (m^2/s^3).
pub const ACCEL_PSD: f64 = 0.05;

/// Gain of the magnetometer correction of the rotation phase, per fresh heading.
pub const HEADING_GAIN: f64 = 0.1;

/// What the controller believes at one sample (SI units, radians).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Estimate {
    /// Time (s).
    pub t: f64,
    /// Position (m).
    pub position: Vec3,
    /// Velocity (m/s).
    pub velocity: Vec3,
    /// Rotation (revolution) phase phi, wrapped to (-pi, pi] (rad).
    pub rotation_phase: f64,
    /// Rotation rate |phi_dot| (rad/s).
    pub rotation_rate: f64,
    /// Slow mean of the velocity (m/s): the drift, wind included.
    pub drift_velocity: Vec3,
    /// Horizontal velocity of the precession circle (m/s): revolution-averaged velocity minus
    /// the drift.
    pub precession_velocity: [f64; 2],
}

impl Estimate {
    /// The precession phase: direction of the precession velocity from +X towards +Y (rad).
    pub fn precession_phase(&self) -> f64 {
        self.precession_velocity[1].atan2(self.precession_velocity[0])
    }

    /// Speed on the precession circle (m/s).
    pub fn precession_speed(&self) -> f64 {
        self.precession_velocity[0].hypot(self.precession_velocity[1])
    }
}

/// A two-state (position, velocity) Kalman filter of one axis.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Axis {
    x: [f64; 2],
    p: [[f64; 2]; 2],
}

impl Axis {
    fn new(p0: f64, v0: f64, sd_p: f64, sd_v: f64) -> Self {
        Self {
            x: [p0, v0],
            p: [[sd_p * sd_p, 0.0], [0.0, sd_v * sd_v]],
        }
    }

    /// Constant-velocity prediction over dt with white acceleration of density q.
    fn predict(&mut self, dt: f64, q: f64) {
        let [p, v] = self.x;
        self.x = [p + v * dt, v];
        let [[a, b], [_, d]] = self.p;
        let (dt2, dt3) = (dt * dt, dt * dt * dt);
        let n00 = a + 2.0 * b * dt + d * dt2 + q * dt3 / 3.0;
        let n01 = b + d * dt + q * dt2 / 2.0;
        let n11 = d + q * dt;
        self.p = [[n00, n01], [n01, n11]];
    }

    /// Measurement of state component `i` with variance r.
    fn update(&mut self, i: usize, z: f64, r: f64) {
        let s = self.p[i][i] + r;
        if s <= 0.0 {
            // an exact measurement of an exactly known state: take it
            self.x[i] = z;
            return;
        }
        let k = [self.p[0][i] / s, self.p[1][i] / s];
        let innov = z - self.x[i];
        self.x[0] += k[0] * innov;
        self.x[1] += k[1] * innov;
        let pi = [self.p[i][0], self.p[i][1]];
        for (r_, kr) in k.iter().enumerate() {
            for (c, pic) in pi.iter().enumerate() {
                self.p[r_][c] -= kr * pic;
            }
        }
        // keep the covariance symmetric and non-negative on the diagonal
        let off = 0.5 * (self.p[0][1] + self.p[1][0]);
        self.p[0][1] = off;
        self.p[1][0] = off;
        self.p[0][0] = self.p[0][0].max(0.0);
        self.p[1][1] = self.p[1][1].max(0.0);
    }
}

fn wrap(a: f64) -> f64 {
    a.sin().atan2(a.cos())
}

/// The estimator of one flight.
#[derive(Debug, Clone)]
pub struct Estimator {
    gnss_sd: [f64; 3],
    gnss_velocity_sd: f64,
    baro_sd: f64,
    axes: Option<[Axis; 3]>,
    phase: Option<(f64, f64)>,
    rev_mean: [f64; 2],
    slow_mean: Vec3,
    last_t: Option<f64>,
}

impl Estimator {
    /// An estimator weighing GNSS position noise `gnss_sd` (x, y, z), velocity noise
    /// `gnss_velocity_sd` and barometric noise `baro_sd` (SI).
    pub fn new(gnss_sd: [f64; 3], gnss_velocity_sd: f64, baro_sd: f64) -> Self {
        Self {
            gnss_sd,
            gnss_velocity_sd,
            baro_sd,
            axes: None,
            phase: None,
            rev_mean: [0.0; 2],
            slow_mean: [0.0; 3],
            last_t: None,
        }
    }

    /// Takes the measurements of one sample and returns the estimate.
    pub fn update(&mut self, m: &Measurements) -> Estimate {
        let dt = self.last_t.map_or(0.0, |t0| (m.t - t0).max(0.0));
        self.last_t = Some(m.t);
        let (position, velocity, rotation_phase, rotation_rate) = match &m.truth {
            Some(o) => (o.position, o.velocity, wrap(o.phi()), o.phi_dot().abs()),
            None => self.filter(m, dt),
        };
        // revolution average and slow mean (first-order low-passes)
        let tau_rev = if rotation_rate > 1.0 {
            std::f64::consts::TAU / rotation_rate
        } else {
            0.1
        };
        if dt == 0.0 {
            self.rev_mean = [velocity[0], velocity[1]];
            self.slow_mean = velocity;
        } else {
            let a_rev = 1.0 - (-dt / tau_rev).exp();
            let a_slow = 1.0 - (-dt / SLOW_TAU_S).exp();
            for (m, v) in self.rev_mean.iter_mut().zip(velocity) {
                *m += a_rev * (v - *m);
            }
            for (m, v) in self.slow_mean.iter_mut().zip(velocity) {
                *m += a_slow * (v - *m);
            }
        }
        Estimate {
            t: m.t,
            position,
            velocity,
            rotation_phase,
            rotation_rate,
            drift_velocity: self.slow_mean,
            precession_velocity: [
                self.rev_mean[0] - self.slow_mean[0],
                self.rev_mean[1] - self.slow_mean[1],
            ],
        }
    }

    /// The Kalman filters and the phase filter on the sensor readings.
    fn filter(&mut self, m: &Measurements, dt: f64) -> (Vec3, Vec3, f64, f64) {
        let q = ACCEL_PSD;
        let axes = self.axes.get_or_insert_with(|| {
            // start from the first fix (or zero) with a wide prior
            let p = m.gnss_position.value;
            let z = if m.altitude.fresh {
                m.altitude.value
            } else {
                p[2]
            };
            [
                Axis::new(p[0], 0.0, 10.0, 1.0),
                Axis::new(p[1], 0.0, 10.0, 1.0),
                Axis::new(z, 0.0, 10.0, 1.0),
            ]
        });
        for a in axes.iter_mut() {
            a.predict(dt, q);
        }
        if m.gnss_position.fresh {
            for (k, a) in axes.iter_mut().enumerate() {
                a.update(0, m.gnss_position.value[k], self.gnss_sd[k].powi(2));
                a.update(1, m.gnss_velocity.value[k], self.gnss_velocity_sd.powi(2));
            }
        }
        if m.altitude.fresh {
            axes[2].update(0, m.altitude.value, self.baro_sd.powi(2));
        }
        let rate = if m.gyro.fresh || m.gyro.value != [0.0; 3] {
            let [p, q_, r] = m.gyro.value;
            (p * p + q_ * q_ + r * r).sqrt()
        } else {
            0.0
        };
        let (mut phi, _) = *self.phase.get_or_insert((m.heading.value, rate));
        phi = wrap(phi + rate * dt);
        if m.heading.fresh {
            phi = wrap(phi + HEADING_GAIN * wrap(m.heading.value - phi));
        }
        self.phase = Some((phi, rate));
        (
            [axes[0].x[0], axes[1].x[0], axes[2].x[0]],
            [axes[0].x[1], axes[1].x[1], axes[2].x[1]],
            phi,
            rate,
        )
    }
}
