//! `nanoswim paper --out DIR` writes every picture (valid, non-empty SVG and
//! PNG) and prints the comparison with the paper's claims.

use std::process::Command;

#[test]
fn paper_writes_every_picture() {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("cli_paper_out");
    let _ = std::fs::remove_dir_all(&dir);
    let t = std::time::Instant::now();
    let out = Command::new(env!("CARGO_BIN_EXE_nanoswim"))
        .args(["paper", "--out", dir.to_str().unwrap(), "--samples", "60"])
        .output()
        .expect("binary runs");
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "paper failed: {stderr}");
    assert!(t.elapsed().as_secs() < 60, "paper took {:?}", t.elapsed());
    // the table sits beside the paper's claims
    for claim in [
        "6.5",
        "210",
        "21.2",
        "26.8",
        "1.63",
        "9.27",
        "first-principles",
        "paper-printed",
        "f_0 (Hz)",
        "step-out (Hz)",
    ] {
        assert!(stdout.contains(claim), "missing {claim:?} in:\n{stdout}");
    }
    assert!(stderr.contains("[paper]"), "no progress on stderr");
    let stems = nanoswim::report::figures::figure_stems();
    assert_eq!(stems.len(), 1 + 2 * 9);
    for stem in &stems {
        let svg = std::fs::read_to_string(dir.join(format!("{stem}.svg")))
            .unwrap_or_else(|e| panic!("{stem}.svg: {e}"));
        assert!(svg.len() > 1000, "{stem}.svg is tiny");
        assert!(
            svg.contains("<svg") && svg.trim_end().ends_with("</svg>"),
            "{stem}.svg is not an SVG document"
        );
        assert!(
            svg.contains("<polyline") || svg.contains("<path"),
            "{stem}.svg draws no line"
        );
        let png = std::fs::read(dir.join(format!("{stem}.png")))
            .unwrap_or_else(|e| panic!("{stem}.png: {e}"));
        assert!(png.len() > 5000, "{stem}.png is tiny");
        assert_eq!(
            &png[..8],
            b"\x89PNG\r\n\x1a\n",
            "{stem}.png has no PNG signature"
        );
        let decoder = png::Decoder::new(std::io::Cursor::new(&png));
        let reader = decoder
            .read_info()
            .unwrap_or_else(|e| panic!("{stem}.png does not decode: {e}"));
        let info = reader.info();
        assert!(
            info.width >= 600 && info.height >= 400,
            "{stem}.png is {}x{}",
            info.width,
            info.height
        );
    }
    // the tables: text as printed, JSON records, continued points
    let txt = std::fs::read_to_string(dir.join("paper.txt")).unwrap();
    assert!(
        stdout.starts_with(&txt),
        "paper.txt is not what was printed"
    );
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("paper.json")).unwrap()).unwrap();
    assert_eq!(v["claims"]["f_0_hz"], 6.5);
    for block in ["nominal_physical", "simplified"] {
        for model in ["first-principles", "paper-printed"] {
            let r = &v[block][model];
            assert!(
                r["physical"]["t_m_s"].as_f64().unwrap() > 0.0,
                "{block}/{model}"
            );
            assert_eq!(r["summary"]["model"], model);
        }
    }
    for name in nanoswim::report::paper::TABLE_FILES
        .iter()
        .filter(|n| n.ends_with(".csv"))
    {
        let csv = std::fs::read_to_string(dir.join(name)).unwrap();
        assert!(csv.starts_with("branch,omega,"), "{name}");
        assert!(csv.lines().count() > 10, "{name} has few rows");
    }
    let n = std::fs::read_dir(&dir).unwrap().count();
    assert_eq!(
        n,
        2 * stems.len() + nanoswim::report::paper::TABLE_FILES.len(),
        "unexpected files in {}",
        dir.display()
    );
}
