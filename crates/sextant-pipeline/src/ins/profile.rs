//! Vehicle profiles (`--profile`, `profile = "…"`): what a platform implies for the filter —
//! which motion constraints hold, how fast the in-motion alignment may trust the GNSS course,
//! and how much the mounting may be trusted. No profile assumes a mounting: each one finds it
//! ([`InsParams::auto_mounting`]) unless `imu_mounting_rpy_deg` is configured. Every key a
//! profile sets is listed in docs/gnss_ins.md; `--config` keys override it.

use sextant::fusion::ins::InsParams;

/// A platform.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Profile {
    /// A wheeled road vehicle: the non-holonomic constraint (no lateral or vertical velocity,
    /// Shin 2001 / Groves 2013 section 16.4.2) with the mounting residual estimated through it.
    Car,
    /// A walker with the IMU carried or held: no vehicle constraint (a handheld device points
    /// anywhere), ZUPT/ZARU at rest, walking-speed alignment with a loose course.
    Pedestrian,
    /// A multirotor or fixed-wing drone: free attitude, no vehicle constraint, alignment from
    /// a faster course (crab angle in wind).
    Uav,
    /// A boat: no vehicle constraint (leeway and currents), slow course alignment.
    Boat,
    /// A platform that does not move: ZUPT/ZARU throughout; it navigates the IMU frame (a
    /// mounting cannot be observed without motion), aligned by leveling and a heading source.
    Static,
}

impl Profile {
    /// Every profile.
    pub const ALL: [Profile; 5] = [
        Profile::Car,
        Profile::Pedestrian,
        Profile::Uav,
        Profile::Boat,
        Profile::Static,
    ];

    /// The profile's name (`car`, …).
    pub fn name(self) -> &'static str {
        match self {
            Profile::Car => "car",
            Profile::Pedestrian => "pedestrian",
            Profile::Uav => "uav",
            Profile::Boat => "boat",
            Profile::Static => "static",
        }
    }

    /// The profile named `name` (case-insensitive).
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL
            .into_iter()
            .find(|p| p.name().eq_ignore_ascii_case(name))
    }

    /// Sets the keys this profile implies (docs/gnss_ins.md, "Vehicle profiles").
    pub fn apply(self, p: &mut InsParams) {
        p.auto_mounting = self != Profile::Static;
        p.nhc_enabled = false;
        p.estimate_mounting = false;
        match self {
            Profile::Car => {
                p.nhc_enabled = true;
                p.nhc_sigma_m_s = 0.1;
                p.estimate_mounting = true;
                p.mounting_sigma_deg = 3.0;
                p.align_min_speed_m_s = 0.2;
                p.auto_mounting_min_dv_m_s = 0.2;
                p.align_course_sigma_deg = 3.0;
            }
            Profile::Pedestrian => {
                p.align_min_speed_m_s = 0.5;
                p.auto_mounting_min_dv_m_s = 0.8;
                p.align_course_sigma_deg = 20.0;
                p.static_max_speed_m_s = 0.3;
            }
            Profile::Uav => {
                p.align_min_speed_m_s = 2.0;
                p.auto_mounting_min_dv_m_s = 1.5;
                p.align_course_sigma_deg = 15.0;
            }
            Profile::Boat => {
                p.align_min_speed_m_s = 1.0;
                p.auto_mounting_min_dv_m_s = 1.0;
                p.align_course_sigma_deg = 10.0;
            }
            Profile::Static => {
                p.static_max_speed_m_s = 1.0;
                p.static_accel_std_m_s2 = 0.2;
                p.static_gyro_max_deg_s = 2.0;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_no_profile_fixes_a_mounting() {
        for p in Profile::ALL {
            assert_eq!(Profile::from_name(&p.name().to_uppercase()), Some(p));
            let mut params = InsParams::default();
            p.apply(&mut params);
            assert_eq!(params.imu_mounting_rpy_deg, [0.0; 3]);
            assert_eq!(params.auto_mounting, p != Profile::Static);
        }
        assert_eq!(Profile::from_name("tractor"), None);
    }
}
