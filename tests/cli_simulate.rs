//! `axlelife simulate` on the wheelset model, through the real binary.

mod common;
use common::axlelife;
use std::fs;

#[test]
fn wheelset_case_writes_summary_and_histories() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let r = axlelife(&[
        "simulate",
        "wheelset-smooth",
        "--out",
        out.to_str().unwrap(),
        "--duration-s",
        "0.4",
    ]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let s: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    for f in [
        "time_step_s",
        "steps",
        "wall_time_s",
        "realtime_factor",
        "static_wheel_load_n",
    ] {
        assert!(s[f].as_f64().unwrap() > 0.0, "{f}: {s}");
    }
    assert_eq!(s["seed"].as_u64(), Some(1));
    let p0 = s["static_wheel_load_n"].as_f64().unwrap();
    // (car body/4 + bogie/2 + wheelset) g / 2 for the paper's vehicle.
    assert!((p0 - (33786.0 / 4.0 + 2056.0 / 2.0 + 1627.0) * 9.80665 / 2.0).abs() < 1e-6);
    for w in s["wheel_rail_force"].as_array().unwrap() {
        let mean = w["mean_n"].as_f64().unwrap();
        // On a smooth track the mean contact force is the static load (0.1 %).
        assert!((mean / p0 - 1.0).abs() < 1e-3, "{mean} vs {p0}");
        assert!(w["peak_n"].as_f64().unwrap() > mean);
    }
    let cols = axlelife::report_io::read_parquet(&out.join("histories.parquet")).unwrap();
    let names: Vec<&str> = cols.iter().map(|c| c.0.as_str()).collect();
    assert_eq!(
        names,
        [
            "time_s",
            "wheel_rail_force_left_n",
            "wheel_rail_force_right_n",
            "wheelset_displacement_m",
            "rail_displacement_left_m"
        ]
    );
    let t = &cols[0].1;
    let rate = s["output_rate_hz"].as_f64().unwrap();
    assert!((t[1] - t[0] - 1.0 / rate).abs() < 1e-9);
    // Support passing: the force is modulated at v/spacing = 106.8 Hz at 250 km/h. After the
    // start transient (the sudden start at full speed rings the wheel–track resonance near
    // 130 Hz for ~0.1 s) it is the strongest line of the force spectrum; ±1 FFT bin (3.3 Hz for
    // the 0.3 s analysed).
    let start = (0.1 * rate) as usize;
    let f: Vec<f64> = cols[1].1[start..].to_vec();
    let freq = axlelife::signal::strongest_lines(&f, rate, 50.0, 300.0, 1, 1.0)[0].frequency_hz;
    let bin = rate / f.len() as f64;
    let expect = (250.0 / 3.6) / 0.65;
    assert!(
        (freq - expect).abs() <= bin,
        "strongest line {freq} Hz vs {expect} Hz"
    );
}

#[test]
fn simulate_bad_input() {
    let dir = tempfile::tempdir().unwrap();
    let base = fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/profiles/cases/wheelset-smooth.yaml"
    ))
    .unwrap();
    let write = |name: &str, text: &str| {
        let p = dir.path().join(name);
        fs::write(&p, text).unwrap();
        p.to_string_lossy().into_owned()
    };
    let out = dir.path().join("o");
    let o = out.to_str().unwrap();
    let p = write(
        "chan.yaml",
        &base.replace("wheelset_displacement_m,", "wheel_temperature_c,"),
    );
    let line = base.lines().position(|l| l.contains("channels:")).unwrap() + 1;
    axlelife(&["simulate", &p, "--out", o]).bad_input(&[
        &format!("chan.yaml:{line}:"),
        "wheel_temperature_c",
        "wheel_rail_force_left_n",
    ]);
    let p = write(
        "speed.yaml",
        &base.replace("speed_kmh: 250", "speed_kmh: -5"),
    );
    axlelife(&["simulate", &p, "--out", o]).bad_input(&["speed_kmh", "-5"]);
    let p = write(
        "model.yaml",
        &base.replace("model: wheelset", "model: tram"),
    );
    axlelife(&["simulate", &p, "--out", o]).bad_input(&["tram", "wheelset"]);
    let p = write(
        "veh.yaml",
        &base.replace("vehicle: crh-paper", "vehicle: ice9"),
    );
    axlelife(&["simulate", &p, "--out", o]).bad_input(&["ice9", "crh-paper"]);
    let p = write(
        "rel.yaml",
        &base.replace("vehicle: crh-paper", "vehicle: ../nowhere/v.yaml"),
    );
    axlelife(&["simulate", &p, "--out", o]).bad_input(&["nowhere/v.yaml"]);
    axlelife(&[
        "simulate",
        "wheelset-smooth",
        "--out",
        o,
        "--duration-s",
        "0.01",
    ])
    .bad_input(&["--duration-s", "settle_s"]);
    axlelife(&["simulate", "no-such-case", "--out", o]).bad_input(&["no-such-case"]);
}

#[test]
fn a_curve_no_equilibrium_can_take_is_refused_before_simulating() {
    // 250 m at 450 km/h without cant: 62.5 m/s² uncompensated, far beyond the 4.58 m/s² the
    // paper vehicle can carry. Refused at the case's speed line in well under a second (no
    // static solve is attempted).
    let dir = tempfile::tempdir().unwrap();
    let case = common::write_file(
        dir.path(),
        "tight.yaml",
        "name: tight\nmodel: vehicle\nvehicle: crh-paper\ntrack: crts2-slab\n\
         bearing: tbu-130x240x160\nspeed_kmh: 450\nduration_s: 0.2\nsettle_s: 0.1\n\
         curve: {radius_m: 250, cant_mm: 0}\n\
         output: {rate_hz: 1000, channels: [axlebox1_left_radial_force_n]}\n",
    );
    let t = std::time::Instant::now();
    let r = axlelife(&[
        "simulate",
        case.to_str().unwrap(),
        "--out",
        dir.path().join("out").to_str().unwrap(),
    ]);
    r.bad_input(&[
        "tight.yaml:6",
        "speed_kmh",
        "uncompensated lateral acceleration 62.50",
    ]);
    assert!(t.elapsed().as_secs_f64() < 10.0, "{:?}", t.elapsed());
    assert!(!dir.path().join("out").exists());
}
