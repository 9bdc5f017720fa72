//! `crease curve` on a PNG mask with no strength option: the level set's discrepancy rule.

use crease::curve::io;
use crease::curve::shapes::{noisy_mask, MaskShape};
use std::process::Command;

#[test]
fn levelset_default_reports_its_noise_estimate_target_and_reason() {
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("l.png");
    let mask = noisy_mask(MaskShape::L, 128, 1.5, 5);
    io::write_atomic(&png, &io::png::encode_mask(&mask).unwrap()).unwrap();
    let report = dir.path().join("r.json");
    let out = dir.path().join("out.png");
    let r = Command::new(env!("CARGO_BIN_EXE_crease"))
        .args(["curve", png.to_str().unwrap(), "-o", out.to_str().unwrap()])
        .args(["--report", report.to_str().unwrap()])
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&r.stdout);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    assert!(
        stdout.contains("discrepancy rule, noise estimate σ̂ = "),
        "{stdout}"
    );
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&report).unwrap()).unwrap();
    let sigma = json["noise_estimate"].as_f64().unwrap();
    assert!(sigma > 0.3 && sigma < 1.5, "{sigma}");
    assert_eq!(json["target_displacement"].as_f64().unwrap(), sigma);
    assert!(json["displacement"].as_f64().unwrap() > 0.0);
    let reason = json["stop_reason"].as_str().unwrap();
    assert!(
        reason == "discrepancy" || reason == "stationary",
        "{reason}"
    );
    assert!(json["options_resolved"]["time"].is_null());
    assert_eq!(json["options_resolved"]["discrepancy"], 1.0);

    // --time keeps the fixed-time behaviour and reports no rule.
    let r = Command::new(env!("CARGO_BIN_EXE_crease"))
        .args(["curve", png.to_str().unwrap(), "-o", out.to_str().unwrap()])
        .args(["--time", "2", "--report", report.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&report).unwrap()).unwrap();
    assert_eq!(json["stop_reason"], "time_reached");
    assert!(json["noise_estimate"].is_null());
    assert!(!String::from_utf8_lossy(&r.stdout).contains("discrepancy rule"));
}
