//! `report.html`: one self-contained file (styles inline, plots embedded as PNG data URIs, no
//! script, nothing fetched): the verdict first, the pass/fail table, then each test with its
//! plots, instrument, scenario as run and runs, then the provenance.

use super::criteria::Outcome;
use super::report::{
    instrument_rows, limit_text, margin_text, provenance_rows, scenario_text, source_text,
    value_text,
};
use super::results::ProgrammeResult;
use super::runner::RunRecord;
use std::collections::BTreeMap;
use std::path::PathBuf;

/// Escapes text for HTML.
pub fn escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

/// Standard base64 (RFC 4648, with padding), for data URIs.
pub fn base64(bytes: &[u8]) -> String {
    const A: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for chunk in bytes.chunks(3) {
        let b = [chunk[0], *chunk.get(1).unwrap_or(&0), *chunk.get(2).unwrap_or(&0)];
        let n = (b[0] as u32) << 16 | (b[1] as u32) << 8 | b[2] as u32;
        for k in 0..4 {
            if k <= chunk.len() {
                out.push(A[(n >> (18 - 6 * k) & 63) as usize] as char);
            } else {
                out.push('=');
            }
        }
    }
    out
}

/// A run's status, saying when it is another test's run of the same scenario.
pub fn status(b: &super::results::RunBrief) -> String {
    if b.stored_as == b.id {
        b.status.clone()
    } else {
        format!("{} (the run of {}: the same scenario)", b.status, b.stored_as)
    }
}

fn class(o: Outcome) -> &'static str {
    match o {
        Outcome::Pass | Outcome::ExpectedFail => "pass",
        Outcome::Fail | Outcome::UnexpectedPass => "fail",
        _ => "unjudged",
    }
}

const STYLE: &str = "body{font-family:'DejaVu Sans',Arial,sans-serif;margin:0 auto;padding:16px 24px;max-width:1100px;color:#222;}\
h1{font-size:26px;margin:8px 0}h2{font-size:21px;margin-top:28px;border-bottom:1px solid #ccc}h3{font-size:18px}\
.verdict{font-size:20px;font-weight:bold;padding:12px 16px;border-radius:6px;margin:12px 0}\
.verdict.pass{background:#dff3df;color:#145214}.verdict.fail{background:#f8dada;color:#7a1010}.verdict.unjudged{background:#f6ecd0;color:#5c4500}\
table{border-collapse:collapse;width:100%;margin:8px 0;font-size:13px;table-layout:fixed;overflow-wrap:anywhere}\
th,td{border:1px solid #ccc;padding:4px 6px;text-align:left;vertical-align:top}th{background:#f0f0f0}\
td.pass{background:#e6f5e6}td.fail{background:#fbe0e0;font-weight:bold}td.unjudged{background:#f8f0d8}\
figure{margin:10px 0;max-width:100%;overflow:hidden}figure img{display:block;max-width:100%;height:auto;box-sizing:border-box;border:1px solid #ddd}\
figcaption{font-size:12px;color:#555}pre{background:#f7f7f7;padding:8px;overflow:auto;max-height:420px;font-size:12px}\
.kv{width:auto;min-width:50%;table-layout:auto}.note{color:#555;font-size:13px}";

/// The page, with each test's two PNG plots read from `plots` (test name → files).
pub fn page(
    r: &ProgrammeResult,
    runs: &BTreeMap<String, RunRecord>,
    plots: &BTreeMap<String, [PathBuf; 2]>,
) -> String {
    let mut h = String::new();
    h += &format!(
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>Test programme {}</title><style>{STYLE}</style></head><body>\n",
        escape(&r.programme)
    );
    h += &format!("<h1>Test programme {}</h1>\n", escape(&r.programme));
    h += &format!(
        "<div class=\"verdict {}\" id=\"verdict\">{}</div>\n",
        class(r.verdict),
        escape(&r.verdict_line())
    );
    h += &format!("<p class=\"note\" id=\"timing\">{}</p>\n", escape(&r.timing_line()));
    if !r.description.is_empty() {
        h += &format!("<p>{}</p>\n", escape(&r.description));
    }
    if !r.missing_runs.is_empty() {
        h += &format!(
            "<p class=\"note\">Runs not in this result: {}</p>\n",
            escape(&r.missing_runs.join(", "))
        );
    }
    h += "<h2>Results</h2>\n<table id=\"results\"><colgroup><col style=\"width:13%\"><col style=\"width:15%\"><col style=\"width:11%\"><col style=\"width:18%\"><col style=\"width:10%\"><col style=\"width:15%\"><col style=\"width:18%\"></colgroup>\n";
    h += "<tr><th>test</th><th>criterion</th><th>value</th><th>limit</th><th>margin</th><th>outcome</th><th>source of the limit</th></tr>\n";
    for t in &r.tests {
        for c in &t.criteria {
            let outcome = if c.reason.is_empty() {
                c.outcome.as_str().to_string()
            } else {
                format!(
                    "{}<br><span class=\"note\">{}</span>",
                    c.outcome.as_str(),
                    escape(&c.reason)
                )
            };
            h += &format!(
                "<tr><td><a href=\"#test-{0}\">{0}</a></td><td>{1}</td><td>{2}</td><td>{3}</td><td>{4}</td><td class=\"{5}\">{6}</td><td>{7}</td></tr>\n",
                escape(&t.name),
                escape(&c.criterion.name),
                escape(&value_text(c)),
                escape(&limit_text(c)),
                escape(&margin_text(c)),
                class(c.outcome),
                outcome,
                escape(&source_text(c))
            );
        }
    }
    h += "</table>\n<h2>Tests</h2>\n";
    for t in &r.tests {
        h += &format!(
            "<section id=\"test-{0}\"><h3>{0} — <span class=\"{1}\">{2}</span></h3>\n",
            escape(&t.name),
            class(t.outcome),
            t.outcome.as_str()
        );
        if !t.description.is_empty() {
            h += &format!("<p>{}</p>\n", escape(&t.description));
        }
        let sets = if t.sets.is_empty() { "none".to_string() } else { t.sets.join(" ") };
        h += &format!(
            "<p class=\"note\">Base scenario {} ({}); overrides: <code>{}</code>",
            escape(&t.scenario),
            escape(&t.scenario_origin),
            escape(&sets)
        );
        if !t.params.is_empty() {
            h += &format!("; runs over {}", escape(&t.params.join("; ")));
        }
        h += "</p>\n";
        for c in &t.criteria {
            if let Some(why) = &c.criterion.expected_to_fail {
                h += &format!(
                    "<p class=\"note\">{} is expected to fail: {}</p>\n",
                    escape(&c.criterion.name),
                    escape(why)
                );
            }
        }
        if let Some(files) = plots.get(&t.name) {
            for (file, what) in files.iter().zip(["azimuth", "tilt"]) {
                let data = std::fs::read(file).map(|b| base64(&b)).unwrap_or_default();
                h += &format!(
                    "<figure class=\"plot\"><img alt=\"{0}: {what} of H\" src=\"data:image/png;base64,{data}\"><figcaption>{0}: {what}, with the limits drawn as dashed lines</figcaption></figure>\n",
                    escape(&t.name)
                );
            }
        }
        h += "<table><tr><th>run</th><th>values</th><th>status</th><th>scenario hash</th></tr>\n";
        for b in &t.runs {
            h += &format!(
                "<tr><td>{}</td><td>{}</td><td>{}</td><td><code>{}</code></td></tr>\n",
                escape(&b.id),
                escape(&b.values.join(", ")),
                escape(&status(b)),
                b.scenario_hash
            );
        }
        h += "</table>\n";
        if let Some(run) = t.runs.iter().find_map(|b| runs.get(&b.stored_as)) {
            h += "<table class=\"kv\"><tr><th colspan=\"2\">instrument as simulated</th></tr>\n";
            for (k, v) in instrument_rows(run) {
                h += &format!("<tr><td>{}</td><td>{}</td></tr>\n", escape(&k), escape(&v));
            }
            h += "</table>\n";
            h += &format!(
                "<details><summary>scenario as run ({}, every key)</summary><pre>{}</pre></details>\n",
                escape(&run.id),
                escape(&scenario_text(run))
            );
        }
        h += "</section>\n";
    }
    h += "<h2>Provenance</h2>\n<table class=\"kv\">\n";
    for (k, v) in provenance_rows(r) {
        h += &format!("<tr><td>{}</td><td>{}</td></tr>\n", escape(&k), escape(&v));
    }
    h += "</table>\n</body></html>\n";
    h
}

#[cfg(test)]
mod tests {
    use super::*;

    /// RFC 4648's test vectors.
    #[test]
    fn base64_matches_the_rfc() {
        for (plain, enc) in [
            ("", ""),
            ("f", "Zg=="),
            ("fo", "Zm8="),
            ("foo", "Zm9v"),
            ("foob", "Zm9vYg=="),
            ("fooba", "Zm9vYmE="),
            ("foobar", "Zm9vYmFy"),
        ] {
            assert_eq!(base64(plain.as_bytes()), enc);
        }
    }
}
