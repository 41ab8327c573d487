//! Onboard sensors, each sampled at its own rate with seeded noise, bias and quantisation:
//! a rate gyro (body rates), a magnetometer (heading of the wing, hence the rotation phase),
//! a barometric altimeter and a GNSS receiver (position and velocity), or the exact state.
//!
//! A reading is `quantise(truth + bias + sd * n)` with n standard normal, drawn from the
//! sensor's own `ChaCha8Rng` seeded from (`sensors.seed`, sensor index), so one sensor's
//! draws never depend on another's and the same seed gives the same readings bit for bit.
//! Sensors are read at the controller's sample times: a sensor of rate f delivers a fresh
//! reading at the first controller sample at or after each k / f (its rate should not exceed
//! the controller's); between readings its last value is held and marked stale.
//!
//! Defaults (documented in `docs/guidance.md` with their datasheet class): a consumer MEMS
//! IMU gyro (0.1 deg/s rms at 200 Hz, 0.5 deg/s bias), a MEMS magnetometer (2 deg heading
//! rms at 100 Hz), a MEMS barometer (0.1 m rms, 0.05 m steps at 25 Hz) and a consumer GNSS
//! receiver (5 Hz, 1.5 m horizontal and 3 m vertical rms, 0.05 m/s velocity rms).

use rand_chacha::rand_core::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use crate::dispersion::norm_inv;
use crate::kinematics::Vec3;
use crate::observation::Observation;
use crate::validate::{finite, finite_at_least, positive, InvalidValue};

/// Which sensors the controller reads.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum SensorKind {
    /// The exact state at every sample (a reference, not hardware).
    #[default]
    Perfect,
    /// The gyro, magnetometer, barometer and GNSS of the `[sensors.*]` tables.
    Realistic,
}

/// One noisy channel: rate, noise, bias and quantisation, in the unit of its table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Channel {
    /// Readings per second (Hz), > 0.
    pub rate_hz: f64,
    /// Standard deviation of the white noise of one reading.
    pub noise_sd: f64,
    /// Constant bias added to every reading.
    pub bias: f64,
    /// Quantisation step (0 = none).
    pub quantum: f64,
}

impl Channel {
    fn validate(&self, key: &str) -> Result<(), InvalidValue> {
        positive(&format!("{key}.rate_hz"), self.rate_hz)?;
        finite_at_least(&format!("{key}.noise_sd"), self.noise_sd, 0.0)?;
        finite(&format!("{key}.bias"), self.bias)?;
        finite_at_least(&format!("{key}.quantum"), self.quantum, 0.0)
    }
}

/// A sensor table of the four channel keys with its own defaults.
macro_rules! channel_spec {
    ($(#[$doc:meta])* $name:ident, $unit:literal, $rate:expr, $sd:expr, $bias:expr, $q:expr) => {
        $(#[$doc])*
        #[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
        #[serde(deny_unknown_fields, default)]
        pub struct $name {
            /// Readings per second (Hz), > 0.
            pub rate_hz: f64,
            #[doc = concat!("Standard deviation of the white noise of one reading (", $unit, ").")]
            pub noise_sd: f64,
            #[doc = concat!("Constant bias added to every reading (", $unit, ").")]
            pub bias: f64,
            #[doc = concat!("Quantisation step (", $unit, "; 0 = none).")]
            pub quantum: f64,
        }

        impl Default for $name {
            fn default() -> Self {
                Self { rate_hz: $rate, noise_sd: $sd, bias: $bias, quantum: $q }
            }
        }

        impl $name {
            fn channel(&self) -> Channel {
                Channel {
                    rate_hz: self.rate_hz,
                    noise_sd: self.noise_sd,
                    bias: self.bias,
                    quantum: self.quantum,
                }
            }
        }
    };
}

channel_spec!(
    /// `[sensors.gyro]`: rate gyro on three body axes, in deg/s. Default: a consumer MEMS IMU
    /// class (0.1 deg/s rms at 200 Hz, about 0.007 deg/s/sqrt(Hz); 0.5 deg/s bias left after
    /// calibration; 16 bits over +-2000 deg/s, 0.061 deg/s steps).
    GyroSpec, "deg/s", 200.0, 0.1, 0.5, 0.061
);
channel_spec!(
    /// `[sensors.magnetometer]`: magnetometer or sun sensor read as the heading of the wing
    /// (the revolution angle phi), in deg. Default: a MEMS magnetometer class, 2 deg rms at
    /// 100 Hz, 1 deg residual hard-iron bias, 0.1 deg steps.
    MagnetometerSpec, "deg", 100.0, 2.0, 1.0, 0.1
);
channel_spec!(
    /// `[sensors.barometer]`: barometric altitude, in m. Default: a MEMS barometer class
    /// (about 1 Pa rms, 0.1 m, at 25 Hz; 0.05 m steps; a 0.5 m weather offset as bias).
    BarometerSpec, "m", 25.0, 0.1, 0.5, 0.05
);

/// GNSS receiver: position and velocity at one rate. Default: a consumer receiver class
/// (u-blox M8/M10 datasheets: 5 Hz navigation, 1.5 m CEP horizontal, 0.05 m/s velocity);
/// noise is white per fix, which ignores the slow correlation of real GNSS errors.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct GnssSpec {
    /// Fixes per second (Hz), > 0.
    pub rate_hz: f64,
    /// Horizontal position noise per axis (m, rms).
    pub horizontal_sd_m: f64,
    /// Vertical position noise (m, rms).
    pub vertical_sd_m: f64,
    /// Velocity noise per axis (m/s, rms).
    pub velocity_sd_m_s: f64,
}

impl Default for GnssSpec {
    fn default() -> Self {
        Self {
            rate_hz: 5.0,
            horizontal_sd_m: 1.5,
            vertical_sd_m: 3.0,
            velocity_sd_m_s: 0.05,
        }
    }
}

/// The `[sensors]` table.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SensorsSpec {
    /// `"perfect"` (default) or `"realistic"`.
    pub kind: SensorKind,
    /// Seed of every sensor's noise.
    pub seed: u64,
    /// `[sensors.gyro]`.
    pub gyro: GyroSpec,
    /// `[sensors.magnetometer]`.
    pub magnetometer: MagnetometerSpec,
    /// `[sensors.barometer]`.
    pub barometer: BarometerSpec,
    /// `[sensors.gnss]`.
    pub gnss: GnssSpec,
}

impl Default for SensorsSpec {
    fn default() -> Self {
        Self {
            kind: SensorKind::Perfect,
            seed: 0,
            gyro: GyroSpec::default(),
            magnetometer: MagnetometerSpec::default(),
            barometer: BarometerSpec::default(),
            gnss: GnssSpec::default(),
        }
    }
}

impl SensorsSpec {
    /// Checks every value, naming its key (`sensors.gnss.rate_hz`).
    ///
    /// With `kind = "perfect"` the controller reads the exact state and nothing else, so any
    /// other key given a value other than its default is refused (it would change nothing),
    /// naming the first such key.
    pub fn validate(&self) -> Result<(), InvalidValue> {
        if self.kind == SensorKind::Perfect {
            let given = serde_json::to_value(self).unwrap_or_default();
            let default = serde_json::to_value(Self::default()).unwrap_or_default();
            if let Some((key, value)) = first_difference(&given, &default, "sensors") {
                return Err(InvalidValue {
                    key,
                    value,
                    allowed: "its default with sensors.kind = \"perfect\" (the exact state: no noise, bias, rate or seed is read); set sensors.kind = \"realistic\" first".into(),
                });
            }
        }
        crate::limits::seed("sensors.seed", self.seed)?;
        self.gyro.channel().validate("sensors.gyro")?;
        self.magnetometer
            .channel()
            .validate("sensors.magnetometer")?;
        self.barometer.channel().validate("sensors.barometer")?;
        let g = &self.gnss;
        positive("sensors.gnss.rate_hz", g.rate_hz)?;
        finite_at_least("sensors.gnss.horizontal_sd_m", g.horizontal_sd_m, 0.0)?;
        finite_at_least("sensors.gnss.vertical_sd_m", g.vertical_sd_m, 0.0)?;
        finite_at_least("sensors.gnss.velocity_sd_m_s", g.velocity_sd_m_s, 0.0)
    }
}

/// The first leaf (by key order) where value trees `a` and `b` differ: its dotted key under
/// `prefix` and `a`'s value there, as text.
fn first_difference(
    a: &serde_json::Value,
    b: &serde_json::Value,
    prefix: &str,
) -> Option<(String, String)> {
    match (a, b) {
        (serde_json::Value::Object(x), serde_json::Value::Object(y)) => {
            x.iter().find_map(|(k, v)| {
                let key = format!("{prefix}.{k}");
                match y.get(k) {
                    Some(w) => first_difference(v, w, &key),
                    None => Some((key, v.to_string())),
                }
            })
        }
        _ if a == b => None,
        _ => Some((prefix.to_string(), a.to_string())),
    }
}

/// One sensor's latest reading.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Reading<T> {
    /// The value (SI units, radians).
    pub value: T,
    /// True at the sample where it was taken, false while it is held.
    pub fresh: bool,
}

/// What the sensors say at one controller sample.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Measurements {
    /// Time (s).
    pub t: f64,
    /// The exact state, with perfect sensing only.
    pub truth: Option<Observation>,
    /// Body rates (rad/s).
    pub gyro: Reading<Vec3>,
    /// Heading of the wing, the revolution angle phi wrapped to (-pi, pi] (rad).
    pub heading: Reading<f64>,
    /// Barometric altitude (m).
    pub altitude: Reading<f64>,
    /// GNSS position (m).
    pub gnss_position: Reading<Vec3>,
    /// GNSS velocity (m/s).
    pub gnss_velocity: Reading<Vec3>,
}

/// A noise source: its generator and the time of its next reading.
#[derive(Debug, Clone)]
struct Source {
    rng: ChaCha8Rng,
    rate_hz: f64,
    next: u64,
}

impl Source {
    fn new(seed: u64, index: u64, rate_hz: f64) -> Self {
        let mut key = ChaCha8Rng::seed_from_u64(seed);
        key.set_stream(index + 1);
        Self {
            rng: ChaCha8Rng::seed_from_u64(key.next_u64()),
            rate_hz,
            next: 0,
        }
    }

    /// True (and the schedule advanced) if a reading is due at `t`.
    fn due(&mut self, t: f64) -> bool {
        let k = (t * self.rate_hz + 1e-9).floor();
        if k >= self.next as f64 {
            self.next = k as u64 + 1;
            true
        } else {
            false
        }
    }

    /// A standard normal draw (inverse CDF of a uniform in (0, 1)).
    fn normal(&mut self) -> f64 {
        let u = ((self.rng.next_u64() >> 11) as f64 + 0.5) / (1u64 << 53) as f64;
        norm_inv(u)
    }
}

fn quantise(x: f64, q: f64) -> f64 {
    if q > 0.0 {
        (x / q).round() * q
    } else {
        x
    }
}

/// The sensors of one flight, with their noise generators.
#[derive(Debug, Clone)]
pub struct SensorSuite {
    spec: SensorsSpec,
    gyro: Source,
    mag: Source,
    baro: Source,
    gnss: Source,
    last: Measurements,
}

impl SensorSuite {
    /// The sensors of `spec` at the start of a flight.
    pub fn new(spec: &SensorsSpec) -> Self {
        Self {
            spec: *spec,
            gyro: Source::new(spec.seed, 0, spec.gyro.rate_hz),
            mag: Source::new(spec.seed, 1, spec.magnetometer.rate_hz),
            baro: Source::new(spec.seed, 2, spec.barometer.rate_hz),
            gnss: Source::new(spec.seed, 3, spec.gnss.rate_hz),
            last: Measurements::default(),
        }
    }

    /// The readings at a controller sample with true state `obs`.
    pub fn read(&mut self, obs: &Observation) -> Measurements {
        let t = obs.t;
        let mut m = self.last;
        m.t = t;
        for r in [
            &mut m.gyro.fresh,
            &mut m.heading.fresh,
            &mut m.altitude.fresh,
            &mut m.gnss_position.fresh,
            &mut m.gnss_velocity.fresh,
        ] {
            *r = false;
        }
        if self.spec.kind == SensorKind::Perfect {
            m.truth = Some(*obs);
            self.last = m;
            return m;
        }
        let deg = 1f64.to_radians();
        if self.gyro.due(t) {
            let c = self.spec.gyro.channel();
            let mut w = [0.0; 3];
            for (k, wk) in w.iter_mut().enumerate() {
                let x = obs.body_rates[k] / deg + c.bias + c.noise_sd * self.gyro.normal();
                *wk = quantise(x, c.quantum) * deg;
            }
            m.gyro = Reading {
                value: w,
                fresh: true,
            };
        }
        if self.mag.due(t) {
            let c = self.spec.magnetometer.channel();
            let wrapped = obs.phi().sin().atan2(obs.phi().cos());
            let x = wrapped / deg + c.bias + c.noise_sd * self.mag.normal();
            let h = quantise(x, c.quantum) * deg;
            m.heading = Reading {
                value: h.sin().atan2(h.cos()),
                fresh: true,
            };
        }
        if self.baro.due(t) {
            let c = self.spec.barometer.channel();
            let x = obs.altitude() + c.bias + c.noise_sd * self.baro.normal();
            m.altitude = Reading {
                value: quantise(x, c.quantum),
                fresh: true,
            };
        }
        if self.gnss.due(t) {
            let g = self.spec.gnss;
            let sd = [g.horizontal_sd_m, g.horizontal_sd_m, g.vertical_sd_m];
            let mut p = obs.position;
            for (k, pk) in p.iter_mut().enumerate() {
                *pk += sd[k] * self.gnss.normal();
            }
            let mut v = obs.velocity;
            for vk in v.iter_mut() {
                *vk += g.velocity_sd_m_s * self.gnss.normal();
            }
            m.gnss_position = Reading {
                value: p,
                fresh: true,
            };
            m.gnss_velocity = Reading {
                value: v,
                fresh: true,
            };
        }
        self.last = m;
        m
    }
}
