//! Running stability of the shipped vehicle: no hunting at 1.1 × the reference route's
//! 350 km/h line speed, through the real binary (`simulate`), with the same car at the yaw
//! damping that hunts as the control that shows the check can fail.
//!
//! Hunting is a self-excited lateral limit cycle of the bogies. It does not decay, so the
//! track-shift force ΣY of a wheelset (left + right lateral wheel force) grows from the
//! random response of the track irregularity to the cycle's amplitude within a few seconds.
//! Measured (seeds 7 and 11, 0.5 s blocks over 7 s, docs/references.md §31): at 250 kN·s/m
//! the RMS of ΣY reaches 12–13 kN from 2 s on at 3.4 Hz; at 750 kN·s/m it stays at 0.8–1.9 kN.
//! The thresholds sit between the two with a factor of about 2 to either side.

mod common;
use common::axlelife;
use std::fs;
use std::path::Path;

/// The stability case: the shipped car (or `vehicle`), 385 km/h, the TB/T 3352 irregularity
/// with rail roughness, round wheels, 5 s, the four wheelsets' lateral wheel forces at 1 kHz.
fn case(vehicle: &str) -> String {
    let mut s = format!(
        "name: running-stability\nmodel: vehicle\nvehicle: {vehicle}\ntrack: crts2-slab\n\
         bearing: tbu-130x240x160\nspeed_kmh: 385\nduration_s: 5.0\nsettle_s: 0.0\nseed: 7\n\
         excitation:\n  track_irregularity:\n    spectrum: cn-hsr-ballastless\n    \
         rail_roughness: {{offset_db: 0}}\noutput:\n  rate_hz: 1000\n  channels:\n"
    );
    for w in 1..=4 {
        for side in ["left", "right"] {
            s.push_str(&format!("    - wheel{w}_{side}_lateral_force_n\n"));
        }
    }
    s
}

/// RMS of each wheelset's ΣY over the last second of the run at `vehicle`, N.
fn last_second_sum_y_rms(dir: &Path, vehicle: &str) -> Vec<f64> {
    let file = dir.join(format!("case-{}.yaml", vehicle.len()));
    fs::write(&file, case(vehicle)).unwrap();
    let out = dir.join(format!("out-{}", vehicle.len()));
    let r = axlelife(&[
        "simulate",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "-q",
    ]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let cols = axlelife::report_io::read_parquet(&out.join("histories.parquet")).unwrap();
    let column = |name: &str| &cols.iter().find(|c| c.0 == name).expect(name).1;
    let time = column("time_s");
    let from = time.iter().position(|&t| t >= 4.0).unwrap();
    (1..=4)
        .map(|w| {
            let left = column(&format!("wheel{w}_left_lateral_force_n"));
            let right = column(&format!("wheel{w}_right_lateral_force_n"));
            let sum: Vec<f64> = (from..time.len()).map(|i| left[i] + right[i]).collect();
            let mean = sum.iter().sum::<f64>() / sum.len() as f64;
            (sum.iter().map(|y| (y - mean).powi(2)).sum::<f64>() / sum.len() as f64).sqrt()
        })
        .collect()
}

#[test]
fn shipped_vehicle_does_not_hunt_at_385_kmh_and_the_old_yaw_damping_does() {
    let dir = tempfile::tempdir().unwrap();
    let stable = last_second_sum_y_rms(dir.path(), "crh-paper");
    assert!(
        stable.iter().all(|&r| r < 5e3),
        "shipped car: ΣY RMS {stable:?} N"
    );
    // The control: the same car with 250 kN·s/m of yaw damping hunts.
    let shipped = Path::new(env!("CARGO_MANIFEST_DIR")).join("profiles/vehicles/crh-paper.yaml");
    let text = fs::read_to_string(shipped).unwrap();
    assert!(text.contains("yaw_damper_n_s_per_m: 750000"));
    let soft = dir.path().join("crh-paper-soft-yaw.yaml");
    fs::write(
        &soft,
        text.replace(
            "yaw_damper_n_s_per_m: 750000",
            "yaw_damper_n_s_per_m: 250000",
        ),
    )
    .unwrap();
    let hunting = last_second_sum_y_rms(dir.path(), soft.to_str().unwrap());
    let worst = hunting.iter().cloned().fold(0.0, f64::max);
    assert!(worst > 8e3, "250 kN·s/m: ΣY RMS {hunting:?} N");
}
