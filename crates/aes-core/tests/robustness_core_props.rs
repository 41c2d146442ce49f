//! Property tests of the public core functions with hostile arguments (NaN,
//! ±∞, ±0, ±`f64::MAX`, subnormals, huge, negative, any bit pattern) mixed
//! with plausible ones: no panic (a panic fails the test), no non-finite
//! output where the function promises finite ones, and the physical limits
//! (brake forces within μ·F_z and the actuator cap, realised yaw moment =
//! moment of the forces, steering within the angle limit and the rate window
//! around the measured angle).
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::indexing_slicing,
    clippy::panic,
    clippy::arithmetic_side_effects
)]

use aes_core::capability::{estimate_capabilities, CapabilityInput};
use aes_core::control::allocation::yaw_moment_of_forces_nm;
use aes_core::control::controller::STEERING_ACTUATOR_TIME_CONSTANT_S;
use aes_core::control::{
    allocate_brakes, tracking_errors, wheel_force_limits_n, ControlInput, ControlMode,
    ControllerState, MotionController, Pose2,
};
use aes_core::drivable::DrivableSpace;
use aes_core::geometry::Obb;
use aes_core::limits::{MAX_PATHS, MAX_TARGETS};
use aes_core::math::wrap_angle;
use aes_core::path::{Breakpoint, Path, Side};
use aes_core::planner::{plan_paths, PathSet, PlanInput};
use aes_core::ranking::evaluate_paths;
use aes_core::road::{from_road, to_road, RoadPoint};
use aes_core::selection::{monitor_active, resample_fine, FinePath};
use aes_core::target::{Target, TargetKind, TargetSet};
use aes_core::trigger::{time_to_collision_s, trigger_decision, TriggerDecision, TtcInput};
use aes_core::{Tuning, Vehicle};
use aes_testkit::strategies::{
    capability_scenario as scenario, control_mode as mode, hostile, mostly,
};
use proptest::prelude::*;

fn plan_input() -> impl Strategy<Value = PlanInput> {
    (
        (
            mostly(0.0..45.0),
            mostly(-0.5..0.5),
            mostly(-0.3..0.3),
            mostly(-0.01..0.01),
        ),
        (mostly(1.0..8.0), mostly(-5.0..-0.5), mostly(-8.0..2.0)),
        (
            mostly(0.1..1.2),
            mostly(0.1..1.2),
            mostly(0.0..1.0),
            mostly(0.0..1.0),
        ),
        scenario(),
    )
        .prop_map(
            |((v, r, h, k), (left, right, ax), (mf, mr, sf, sr), scenario)| PlanInput {
                speed_mps: v,
                yaw_rate_radps: r,
                heading_rad: h,
                road_curvature_per_m: k,
                left_limit_m: left,
                right_limit_m: right,
                accel_x_mps2: ax,
                mu_front: mf,
                mu_rear: mr,
                brake_effectiveness_front: sf,
                brake_effectiveness_rear: sr,
                scenario,
            },
        )
}

fn sample_is_finite(p: &Path, t: f64) -> bool {
    let s = p.sample_at(t);
    [
        s.time_s,
        s.x_m,
        s.y_m,
        s.heading_rad,
        s.curvature_per_m,
        s.speed_mps,
        s.accel_x_mps2,
    ]
    .iter()
    .all(|x| x.is_finite())
}

/// A plausible target; `extreme` replaces one field by an extreme value
/// that `Target::validate` still accepts.
fn target() -> impl Strategy<Value = Target> {
    (
        (-10.0..80.0_f64, -8.0..8.0_f64, -3.2..3.2_f64, 0.0..20.0_f64),
        (0.0..6.0_f64, 0.0..3.0_f64, -1.0..1.0_f64, -8.0..3.0_f64),
    )
        .prop_map(|((x, y, h, v), (l, w, r, a))| Target {
            x_m: x,
            y_m: y,
            heading_rad: h,
            speed_mps: v,
            length_m: l,
            width_m: w,
            yaw_rate_radps: r,
            accel_mps2: a,
            kind: TargetKind::Vehicle,
        })
}

fn extreme_target() -> impl Strategy<Value = Target> {
    let extreme = prop::sample::select(vec![0.0, 5e-324, 1e-300, 1e6, 1e300, f64::MAX]);
    (target(), 0..8_u8, extreme, any::<bool>()).prop_map(|(mut t, i, x, negative)| {
        let signed = if negative { -x } else { x };
        match i {
            0 => t.x_m = signed,
            1 => t.y_m = signed,
            2 => t.heading_rad = signed,
            3 => t.speed_mps = x,
            4 => t.length_m = x,
            5 => t.width_m = x,
            6 => t.yaw_rate_radps = signed,
            _ => t.accel_mps2 = signed,
        }
        t
    })
}

fn planned_set(speed_mps: f64) -> PathSet {
    let mut set = PathSet::new();
    plan_paths(
        &Vehicle::passenger_car(),
        &Tuning::standard(),
        &PlanInput::straight(speed_mps, 5.25, -1.75),
        &mut set,
    )
    .unwrap();
    assert!(!set.is_empty());
    set
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 128, ..ProptestConfig::default() })]

    #[test]
    fn plan_paths_refuses_or_returns_finite_paths(input in plan_input()) {
        let mut set = PathSet::new();
        if plan_paths(&Vehicle::passenger_car(), &Tuning::standard(), &input, &mut set).is_ok() {
            prop_assert!(set.len() <= MAX_PATHS);
            for p in set.paths() {
                let d = p.duration_s();
                prop_assert!(d.is_finite() && d > 0.0);
                for k in 0..=20 {
                    prop_assert!(sample_is_finite(p, d * f64::from(k) / 20.0), "{input:?}");
                }
            }
        } else {
            prop_assert!(set.is_empty());
        }
    }

    #[test]
    fn capability_estimation_refuses_or_is_finite(
        v in mostly(0.0..60.0), ax in mostly(-10.0..3.0),
        mf in mostly(0.0..1.5), mr in mostly(0.0..1.5), sf in mostly(0.0..1.0), sr in mostly(0.0..1.0),
    ) {
        let input = CapabilityInput {
            speed_mps: v, accel_x_mps2: ax, mu_front: mf, mu_rear: mr,
            brake_effectiveness_front: sf, brake_effectiveness_rear: sr,
        };
        if let Ok(caps) = estimate_capabilities(&Vehicle::passenger_car(), &Tuning::standard(), &input) {
            for c in caps.scenarios {
                for x in [c.decel_mps2, c.speed_mps, c.max_curvature_per_m, c.max_curvature_rate_per_m_s] {
                    prop_assert!(x.is_finite(), "{input:?} -> {c:?}");
                }
                prop_assert!(c.max_curvature_per_m >= 0.0 && c.speed_mps >= 0.0 && c.decel_mps2 <= 0.0);
            }
        }
    }

    #[test]
    fn paths_from_breakpoints_are_refused_exactly_when_implausible_and_sample_finitely(
        dts in prop::collection::vec(prop_oneof![3 => 0.0..1.0_f64, 1 => hostile()], 9),
        curvatures in prop::collection::vec(prop_oneof![3 => -0.2..0.2_f64, 1 => hostile()], 10),
        speeds in prop::collection::vec(prop_oneof![3 => 0.0..40.0_f64, 1 => hostile()], 10),
        heading in mostly(-0.5..0.5), road in mostly(-0.01..0.01), t in hostile(),
    ) {
        let mut time = 0.0;
        let mut bps = [Breakpoint { time_s: 0.0, curvature_per_m: 0.0, speed_mps: 0.0 }; 10];
        for (i, bp) in bps.iter_mut().enumerate() {
            if i > 0 {
                time += dts[i - 1];
            }
            *bp = Breakpoint { time_s: time, curvature_per_m: curvatures[i], speed_mps: speeds[i] };
        }
        // Plausible: the documented bounds of `Path::from_breakpoints`
        // (bounded speeds, curvatures, times, heading and road curvature;
        // segments empty (a jump) or at least 1 µs long).
        let segments: Vec<f64> = bps.windows(2).map(|w| w[1].time_s - w[0].time_s).collect();
        let segments_ok = segments.iter().all(|dt| *dt == 0.0 || *dt >= 1e-6);
        let plausible = segments_ok
            && bps.iter().all(|b| {
                b.time_s.is_finite()
                    && b.time_s <= 1000.0
                    && b.curvature_per_m.abs() <= 1000.0
                    && (0.0..=1000.0).contains(&b.speed_mps)
            })
            && segments.iter().all(|dt| *dt >= 0.0)
            && bps[9].time_s > 0.0
            && heading.abs() <= 100.0
            && road.abs() <= 1.0;
        match Path::from_breakpoints(Side::Left, bps, heading, road) {
            Ok(p) => {
                // Every accepted path samples finitely, anywhere.
                prop_assert!(plausible, "accepted an implausible path: {bps:?}");
                let _ = p.sample_at(t);
                for k in 0..=20 {
                    prop_assert!(sample_is_finite(&p, p.duration_s() * f64::from(k) / 20.0 + 0.5));
                }
            }
            Err(_) => prop_assert!(!plausible, "refused a plausible path: {bps:?}"),
        }
    }

    #[test]
    fn controller_outputs_are_finite_and_within_the_actuator_limits(
        pose in (mostly(-5.0..40.0), mostly(-3.0..3.0), mostly(-0.5..0.5)),
        motion in (mostly(0.0..40.0), mostly(-2.0..2.0), mostly(-1.0..1.0)),
        accel in (mostly(-10.0..3.0), mostly(-8.0..8.0)),
        measured in mostly(-0.6..0.6), mu in mostly(0.05..1.2), dt in mostly(0.005..0.05),
        mode in mode(), steer_ok in any::<bool>(), brake_ok in any::<bool>(),
        previous in prop::option::of(mostly(-0.6..0.6)), path_index in 0..20_usize,
    ) {
        let v = Vehicle::passenger_car();
        let t = Tuning::standard();
        let set = planned_set(20.0);
        let path = set.paths()[path_index % set.len()];
        let fine: FinePath = resample_fine(&path, &t).unwrap();
        let controller = MotionController::try_new(&v, &t).unwrap();
        let mut state = match previous {
            Some(p) => ControllerState { previous_steering_angle_rad: p, initialised: true },
            None => ControllerState::new(),
        };
        let input = ControlInput {
            path_samples: fine.samples(),
            ego_in_path_frame: Pose2 { x_m: pose.0, y_m: pose.1, heading_rad: pose.2 },
            speed_mps: motion.0,
            lateral_velocity_mps: motion.1,
            yaw_rate_radps: motion.2,
            accel_x_mps2: accel.0,
            accel_y_mps2: accel.1,
            driver_steering_angle_rad: measured,
            mode,
            mu,
            dt_s: dt,
            steer_actuator_ok: steer_ok,
            brake_actuator_ok: brake_ok,
        };
        let out = controller.step(&mut state, &input);
        for x in [out.steering_angle_rad, out.yaw_moment_nm, out.commanded_yaw_moment_nm] {
            prop_assert!(x.is_finite(), "{out:?}");
        }
        prop_assert!(state.previous_steering_angle_rad.is_finite());
        let limits = wheel_force_limits_n(&v, mu, accel.0, accel.1, brake_ok);
        for (f, lim) in out.brake_forces_n.iter().zip(limits) {
            prop_assert!(*f >= 0.0 && *f <= lim * (1.0 + 1e-12), "{f} > {lim}");
        }
        let m = yaw_moment_of_forces_nm(&v, out.brake_forces_n);
        prop_assert!((out.yaw_moment_nm - m).abs() <= 1e-9 * (1.0 + m.abs()));
        if !brake_ok {
            prop_assert_eq!(out.brake_forces_n, [0.0; 4]);
        }
        let steers = matches!(out.active_mode, Some(ControlMode::Steering | ControlMode::Combined));
        prop_assert!(!steers || steer_ok);
        if steers && out.fault.is_none() {
            let max = v.max_road_wheel_angle_rad;
            // The angle limit holds whatever the measured angle (within
            // ±0.6 rad or hostile); the rate window around it when it is a
            // reachable measurement.
            prop_assert!(out.steering_angle_rad.abs() <= max, "{out:?}");
            if measured.is_finite() && measured.abs() <= max {
                let window = v.max_road_wheel_rate_radps
                    * STEERING_ACTUATOR_TIME_CONSTANT_S.max(dt);
                prop_assert!((out.steering_angle_rad - measured).abs() <= window + 1e-12);
            }
        }
    }

    #[test]
    fn brake_allocation_stays_within_the_limits_and_realises_its_moment(
        moment in hostile(), limits in prop::array::uniform4(hostile()),
        plausible_moment in -20_000.0..20_000.0_f64,
        plausible_limits in prop::array::uniform4(0.0..9000.0_f64),
    ) {
        let v = Vehicle::passenger_car();
        let t = Tuning::standard();
        for (m, lim) in [(moment, limits), (plausible_moment, plausible_limits), (moment, plausible_limits)] {
            let a = allocate_brakes(&v, &t, m, lim);
            for (f, l) in a.forces_n.iter().zip(lim) {
                let cap = if l.is_finite() && l > 0.0 { l } else { 0.0 };
                prop_assert!(f.is_finite() && *f >= 0.0 && *f <= cap, "{f} vs {l}");
            }
            prop_assert!(a.achieved_yaw_moment_nm.is_finite());
            prop_assert_eq!(a.achieved_yaw_moment_nm, yaw_moment_of_forces_nm(&v, a.forces_n));
            // Never a moment in the wrong direction, never more than asked.
            if m.is_finite() {
                prop_assert!(a.achieved_yaw_moment_nm * m >= 0.0);
                prop_assert!(a.achieved_yaw_moment_nm.abs() <= m.abs() * (1.0 + 1e-12));
            }
        }
    }

    #[test]
    fn wheel_force_limits_are_finite_non_negative_and_capped(
        mu in hostile(), ax in hostile(), ay in hostile(), ok in any::<bool>(),
        mu2 in 0.0..1.5_f64, ax2 in -12.0..5.0_f64, ay2 in -12.0..12.0_f64,
    ) {
        let v = Vehicle::passenger_car();
        for (m, x, y) in [(mu, ax, ay), (mu2, ax2, ay2)] {
            for l in wheel_force_limits_n(&v, m, x, y, ok) {
                prop_assert!(l.is_finite() && l >= 0.0 && l <= v.max_brake_force_per_wheel_n);
            }
        }
    }

    #[test]
    fn ttc_is_never_nan_nor_negative(
        ego in (hostile(), hostile(), hostile(), hostile(), hostile()),
        plausible in (0.0..40.0_f64, -0.5..0.5_f64, -0.3..0.3_f64, -0.01..0.01_f64, -8.0..2.0_f64),
        targets in prop::collection::vec(prop_oneof![target(), extreme_target()], 0..MAX_TARGETS),
    ) {
        let mut set = TargetSet::new();
        for t in targets {
            set.push(t).unwrap();
        }
        let v = Vehicle::passenger_car();
        let tuning = Tuning::standard();
        for (a, b, c, d, e) in [ego, plausible] {
            let ego = TtcInput {
                speed_mps: a,
                yaw_rate_radps: b,
                heading_rad: c,
                road_curvature_per_m: d,
                accel_x_mps2: e,
            };
            let ttc = time_to_collision_s(&v, &tuning, &ego, &set);
            prop_assert!(!ttc.is_nan() && ttc >= 0.0, "{ttc}");
            // Any TTC gives a total trigger decision.
            let _ = trigger_decision(ttc, 0.5, &tuning);
        }
    }

    #[test]
    fn trigger_decision_is_total_and_nan_means_no_threat(ttc in hostile(), tte in hostile()) {
        let d = trigger_decision(ttc, tte, &Tuning::standard());
        if ttc.is_nan() || tte.is_nan() {
            prop_assert_eq!(d, TriggerDecision::None);
        }
    }

    #[test]
    fn evaluation_of_a_planned_set_with_extreme_targets_never_panics(
        speed in 5.0..35.0_f64,
        targets in prop::collection::vec(prop_oneof![target(), extreme_target()], 0..6),
        left in mostly(1.0..8.0), right in mostly(-5.0..-0.5), block in prop::array::uniform4(mostly(-20.0..80.0)),
    ) {
        let v = Vehicle::passenger_car();
        let t = Tuning::standard();
        let set = planned_set(speed);
        let mut targets_set = TargetSet::new();
        for target in targets {
            targets_set.push(target).unwrap();
        }
        let mut drivable = DrivableSpace::new(left, right, 0.5, 80.0, 0.0)
            .unwrap_or_else(|_| DrivableSpace::new(5.25, -1.75, 0.5, 80.0, 0.0).unwrap());
        let _ = drivable.block(block[0], block[1], block[2], block[3]);
        let mut evals = heapless::Vec::new();
        evaluate_paths(&v, &t, set.paths(), &targets_set, &drivable, &mut evals).unwrap();
        prop_assert_eq!(evals.len(), set.len());
        for e in &evals {
            prop_assert!(!e.cost.is_nan() || !e.feasible);
            if e.feasible {
                prop_assert!(e.cost.is_finite());
            }
        }
        // The active-path monitor at any time along the path.
        for tau in [0.0, 0.5, 1.0, 100.0, f64::NAN, -1.0] {
            let _ = monitor_active(&set.paths()[0], tau, &v, &t, &targets_set, &drivable);
        }
    }

    #[test]
    fn tracking_errors_are_finite_or_refused(
        pose in (hostile(), hostile(), hostile()), motion in (hostile(), hostile(), hostile()),
        near in (-2.0..40.0_f64, -2.0..2.0_f64, -1.0..1.0_f64),
    ) {
        let set = planned_set(20.0);
        let fine = resample_fine(&set.paths()[0], &Tuning::standard()).unwrap();
        for (x, y, h) in [pose, near] {
            let p = Pose2 { x_m: x, y_m: y, heading_rad: h };
            if let Ok(e) = tracking_errors(fine.samples(), p, motion.0.abs(), motion.1, motion.2) {
                for v in [e.lateral_error_m, e.heading_error_rad, e.lateral_error_rate_mps,
                          e.heading_error_rate_radps, e.path_curvature_per_m] {
                    prop_assert!(v.is_finite(), "{e:?}");
                }
            }
            let e = tracking_errors(fine.samples(), p, 20.0, 0.0, 0.0);
            if x.is_finite() && y.is_finite() && h.is_finite() && h.abs() < 1.0 && x.abs() < 40.0 && y.abs() < 2.0 {
                prop_assert!(e.is_ok(), "{p:?}: {e:?}");
            }
        }
    }

    #[test]
    fn drivable_space_and_box_queries_never_panic(
        limits in (hostile(), hostile(), hostile(), hostile(), hostile()),
        block in prop::array::uniform4(hostile()),
        obb in (mostly(-30.0..90.0), mostly(-8.0..8.0), mostly(-3.2..3.2), mostly(0.0..6.0), mostly(0.0..3.0)),
    ) {
        let (l, r, w, len, k) = limits;
        let mut space = DrivableSpace::new(l, r, w, len, k)
            .unwrap_or_else(|_| DrivableSpace::new(5.25, -1.75, 0.5, 80.0, 0.002).unwrap());
        let before = space.clone();
        if space.block(block[0], block[1], block[2], block[3]).is_err() {
            prop_assert_eq!(&space, &before);
        }
        if let Ok(b) = Obb::new(obb.0, obb.1, obb.2, obb.3, obb.4) {
            let _ = space.contains_obb(&b);
            let _ = space.contains_hull(&b, &b.inflated(0.5), 0.1);
            let _ = aes_core::collision::distance_obb_obb(&b, &b.inflated(1.0));
        }
        let set = planned_set(15.0);
        let _ = space.check_path(&set.paths()[0], &Vehicle::passenger_car(), &Tuning::standard());
    }

    #[test]
    fn road_frame_transforms_round_trip_where_valid(
        x in mostly(-100.0..100.0), y in mostly(-10.0..10.0), k in mostly(-0.02..0.02),
    ) {
        let p = to_road(x, y, k);
        let (bx, by) = from_road(RoadPoint { s_m: p.s_m, d_m: p.d_m }, k);
        let valid = x.is_finite() && y.is_finite() && k.is_finite()
            && x.abs() <= 100.0 && y.abs() <= 10.0 && k.abs() <= 0.02;
        if valid {
            prop_assert!((bx - x).abs() < 1e-9 && (by - y).abs() < 1e-9, "{x} {y} {k}: {bx} {by}");
        }
        let w = wrap_angle(x);
        if x.is_finite() {
            prop_assert!(w > -core::f64::consts::PI - 1e-12 && w <= core::f64::consts::PI + 1e-12, "{x} -> {w}");
        }
    }

    #[test]
    fn target_predictions_of_plausible_targets_are_finite(t in target(), time in 0.0..10.0_f64, bad in hostile()) {
        let obb = t.pose_at(time);
        prop_assert!(obb.center_x_m.is_finite() && obb.center_y_m.is_finite());
        let bound = t.motion_bound(0.0, time);
        let _ = (bound, t.pose_at(bad), t.motion_bound(bad, time), t.state_at(bad));
        let s = t.state_at(time);
        prop_assert!(s.x_m.is_finite() && s.y_m.is_finite() && s.speed_mps >= 0.0);
    }
}

#[test]
fn road_coordinates_with_a_subnormal_curvature_are_those_of_the_straight_road() {
    // Found by `road_frame_transforms_round_trip_where_valid`: atan2(x·κ, 1)/κ
    // lost every digit for a subnormal x·κ (s = 61 for x = 60.65).
    for k in [5e-324, -5e-324, f64::MIN_POSITIVE, 1e-300, 1e-20] {
        for (x, y) in [(60.652_570_947_406_424, 0.0), (-20.0, 3.0), (80.0, -1.75)] {
            let p = to_road(x, y, k);
            assert!(
                (p.s_m - x).abs() < 1e-12 && (p.d_m - y).abs() < 1e-12,
                "{k}: {p:?}"
            );
        }
    }
    // Continuity across the series threshold |x·κ| = 1e-4 (κ = 1e-6).
    let k = 1e-6;
    for x in [99.9999, 100.0, 100.0001] {
        let p = to_road(x, 2.0, k);
        let expected = (x * k).atan2(1.0 - 2.0 * k) / k;
        assert!(
            (p.s_m - expected).abs() < 1e-12,
            "{x}: {} vs {expected}",
            p.s_m
        );
    }
}

#[test]
fn wrap_angle_stays_in_range_for_huge_angles_and_is_unchanged_for_ordinary_ones() {
    use core::f64::consts::PI;
    // Found by `road_frame_transforms_round_trip_where_valid`: 1.158e232 → −1.38e216.
    for a in [
        1.158_156_546_628_771_2e232,
        -1e300,
        f64::MAX,
        f64::MIN,
        1e17,
        -3e16,
    ] {
        let w = wrap_angle(a);
        assert!(w > -PI && w <= PI, "{a} -> {w}");
    }
    // The floor formula is kept where it is in range (bit for bit).
    for k in -2000..2000 {
        let a = f64::from(k) * 0.37;
        let two_pi = 2.0 * PI;
        let mut expected = a - two_pi * ((a + PI) / two_pi).floor();
        if expected <= -PI {
            expected += two_pi;
        }
        assert_eq!(wrap_angle(a).to_bits(), expected.to_bits(), "{a}");
    }
    assert!(wrap_angle(f64::NAN).is_nan() && wrap_angle(f64::INFINITY).is_nan());
}

#[test]
fn axle_loads_of_an_unvalidated_vehicle_do_not_panic() {
    // Found by the no_std probe's link-time panic check (docs/safety.md):
    // `f64::clamp(0.0, weight)` asserts its bounds and panicked for a NaN
    // weight (a `Vehicle` built field by field with a NaN mass).
    use aes_core::capability::axle_loads_n;
    for mass in [f64::NAN, f64::INFINITY, -1.0, 0.0] {
        let v = Vehicle {
            mass_kg: mass,
            ..Vehicle::passenger_car()
        };
        let _ = axle_loads_n(&v, 0.0);
        let _ = axle_loads_n(&Vehicle::passenger_car(), f64::NAN);
    }
    let (f, r) = axle_loads_n(&Vehicle::passenger_car(), -30.0);
    assert!(f > 0.0 && r == 0.0, "a lifted rear axle: {f} {r}");
}
