//! The documentation against the code: every key, default and range of docs/scenario.md is the
//! code's (each range probed at its bounds through `Scenario::from_toml`), every key the code
//! accepts is documented, every repository path and `docs/…#anchor` named in README.md,
//! docs/*.md and the comments of src/ exists, and every page is on the documentation site
//! (mkdocs.yml) and in its contents page (docs/README.md).

mod common;
use common::{nav_pages, repo, site_pages};
use gyro_rig::config::scenario::{Mode, Scenario, with_origin};
use std::collections::BTreeSet;

/// One row of a key table: its section (`sim`, `motion.harmonics[]`, … or "" at the top
/// level), key, default and allowed cells.
#[derive(Debug, Clone)]
struct Row {
    section: String,
    key: String,
    default: String,
    allowed: String,
}

/// The section a heading names: `## [sim]` → `sim`, `### [[motion.harmonics]]` →
/// `motion.harmonics[]`, `## Top level` → ""; other headings end the key tables.
fn heading_section(line: &str) -> Option<String> {
    let title = line.trim_start_matches('#').trim();
    if title == "Top level" {
        return Some(String::new());
    }
    if let Some(t) = title.strip_prefix("[[").and_then(|t| t.strip_suffix("]]")) {
        return Some(format!("{t}[]"));
    }
    title.strip_prefix('[').and_then(|t| t.strip_suffix(']')).map(str::to_string)
}

/// The cells of a Markdown table row (`\|` inside a cell is not a separator).
fn cells(line: &str) -> Vec<String> {
    let inner = line.trim().trim_start_matches('|').trim_end_matches('|');
    let mut out = vec![String::new()];
    let mut chars = inner.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '\\' if chars.peek() == Some(&'|') => {
                out.last_mut().unwrap().push('|');
                chars.next();
            }
            '|' => out.push(String::new()),
            c => out.last_mut().unwrap().push(c),
        }
    }
    out.into_iter().map(|c| c.trim().to_string()).collect()
}

fn scenario_rows() -> (Vec<Row>, Vec<String>) {
    let text = std::fs::read_to_string(repo("docs/scenario.md")).unwrap();
    let mut section: Option<String> = None;
    let mut headings = Vec::new();
    let mut rows = Vec::new();
    let mut in_key_table = false;
    for line in text.lines() {
        if line.starts_with('#') {
            section = heading_section(line);
            if let Some(s) = &section {
                headings.push(s.clone());
            }
            in_key_table = false;
            continue;
        }
        if !line.starts_with('|') {
            in_key_table = false;
            continue;
        }
        let c = cells(line);
        if c.first().map(String::as_str) == Some("key") {
            assert_eq!(
                c,
                ["key", "default", "unit", "allowed", "meaning"],
                "docs/scenario.md: a key table's columns"
            );
            in_key_table = section.is_some();
            continue;
        }
        if !in_key_table || c[0].starts_with("---") {
            continue;
        }
        let key = c[0].trim_matches('`').to_string();
        rows.push(Row {
            section: section.clone().unwrap(),
            key,
            default: c[1].clone(),
            allowed: c[3].clone(),
        });
    }
    (rows, headings)
}

/// The `--set` arguments that put `value` at `key` of `section`, with what the section needs
/// around it (a harmonic's frequency, a segment's time, a run short enough that a profile's
/// acceleration stays below the speed bound).
fn sets_for(section: &str, key: &str, value: &str) -> Vec<String> {
    match section {
        "" => vec![format!("{key}={value}")],
        "motion.harmonics[]" if key == "frequency_rad_s" => {
            vec![format!("motion.harmonics=[{{ frequency_rad_s = {value} }}]")]
        }
        "motion.harmonics[]" => {
            vec![format!("motion.harmonics=[{{ frequency_rad_s = 1, {key} = {value} }}]")]
        }
        "vehicle.profile[]" => {
            let seg = if key == "t_s" {
                format!("{{ t_s = {value} }}")
            } else {
                format!("{{ t_s = 0, {key} = {value} }}")
            };
            vec![format!("vehicle.profile=[{seg}]"), "sim.duration_s=60".into()]
        }
        s => vec![format!("{s}.{key}={value}")],
    }
}

/// The key as the rig's messages name it.
fn full_key(section: &str, key: &str) -> String {
    match section {
        "" => key.to_string(),
        s if s.ends_with("[]") => format!("{}[0].{key}", s.trim_end_matches("[]")),
        s => format!("{s}.{key}"),
    }
}

const ORIGIN: &str = "docs-probe";

/// The instrument whose own table `section` is (`compass`, `vertical`), if any.
fn table_owner(section: &str) -> Option<&'static str> {
    let table = section.split('.').next()?;
    gyro_rig::instruments::all()
        .into_iter()
        .find(|i| i.part().table == Some(table))
        .map(|i| i.part().name)
}

/// The scenario of `sets`, checked as the command line checks it; a probe of an instrument's
/// own table (the gyro-compass's, the vertical gyro's) puts that instrument on the deck.
fn load(sets: &[String]) -> Result<Scenario, String> {
    let mut all = sets.to_vec();
    if let Some(name) = sets.iter().find_map(|s| table_owner(s)) {
        all.insert(0, format!("instrument={name}"));
    }
    Scenario::from_toml("", ORIGIN, &all)
        .and_then(|s| gyro_rig::instruments::checked(s).map_err(|e| with_origin(ORIGIN, e)))
        .map_err(|e| e.to_string())
}

/// Whether a bad-input message is about `full` (the key it names first), not another key's.
fn about(msg: &str, full: &str) -> bool {
    let m = msg.split_once(&format!("{ORIGIN}: ")).map_or(msg, |(_, m)| m);
    m.starts_with(&format!("{full} ")) || m.starts_with(&format!("key {full} "))
}

/// The keys the code accepts in a section: serde's "unknown field `zz`, expected one of `a`,
/// `b`, …" for a key no section has.
fn accepted(section: &str) -> BTreeSet<String> {
    let e = load(&sets_for(section, "zz_no_such_key", "1")).unwrap_err();
    let list = e.split("expected ").nth(1).unwrap_or_else(|| panic!("{section}: {e}"));
    list.split('`').skip(1).step_by(2).map(str::to_string).collect()
}

/// The serialised default of a section (with a harmonic, a spectrum and a segment present so
/// their keys show).
fn default_value(section: &str, key: &str) -> Option<toml::Value> {
    let base = match section {
        "motion.spectrum" => load(&["motion.spectrum={}".into()]).unwrap(),
        "motion.harmonics[]" | "vehicle.profile[]" => probe_base(section),
        _ => Scenario::default(),
    };
    let mut root = toml::Value::try_from(&base).unwrap();
    // The gyro-compass's table is its own, left out of a scenario at its defaults.
    let compass = gyro_rig::instruments::gyrocompass::config::Compass::default();
    root.as_table_mut().unwrap().insert("compass".into(), toml::Value::try_from(compass).unwrap());
    // So is the vertical gyro's.
    let vertical = gyro_rig::instruments::vertical_gyro::keys::Vertical::default();
    root.as_table_mut()
        .unwrap()
        .insert("vertical".into(), toml::Value::try_from(vertical).unwrap());
    let path = section.trim_end_matches("[]");
    let mut v = &root;
    for part in path.split('.').filter(|p| !p.is_empty()) {
        v = v.get(part)?;
    }
    if let Some(a) = v.as_array() {
        v = a.first()?;
    }
    v.get(key).cloned()
}

/// A number as the docs print it (U+2212 minus, optional ≈) and the tolerance its printed
/// digits carry: half a unit of the last digit (exact when written without ≈ as an integer
/// or with all its digits).
fn doc_number(text: &str) -> Option<(f64, f64, bool)> {
    let t = text.trim();
    let (approx, t) = match t.strip_prefix('≈') {
        Some(r) => (true, r),
        None => (false, t),
    };
    let t = t.replace('−', "-");
    let v: f64 = t.parse().ok()?;
    let (mantissa, exp) = match t.split_once(['e', 'E']) {
        Some((m, e)) => (m.to_string(), e.parse::<i32>().ok()?),
        None => (t.clone(), 0),
    };
    let decimals = mantissa.split_once('.').map_or(0, |(_, d)| d.len()) as i32;
    let unit = 10f64.powi(exp - decimals);
    Some((v, unit, approx))
}

/// The first word or number of a cell.
fn first_token(cell: &str) -> &str {
    cell.split_whitespace().next().unwrap_or("").trim_matches('`')
}

/// The model's value of a `model: X` default: the built-in instrument as the rig builds it.
fn model_value(key: &str) -> f64 {
    let plant = gyro_rig::instruments::directional_gyro::physics::plant::Plant::new(
        &Scenario::default().resolve().plant,
    )
    .unwrap();
    let g = plant.gyro;
    match key {
        "rotor_speed_rad_s" => g.rotor_speed_rad_s,
        "outer_damping_n_m_s_rad" => g.outer_damping_n_m_s_rad,
        "inner_damping_n_m_s_rad" => g.inner_damping_n_m_s_rad,
        "pendulum_length_m" => g.pendulum_length_m,
        "pendulum_damping_ratio" => g.pendulum_damping_ratio,
        "spin_servo_kv_n_m_s_rad" => g.spin_servo_kv_n_m_s_rad,
        k => panic!("docs/scenario.md: gyro.{k} has a model default the rig does not read back"),
    }
}

/// Every key the code accepts has a row (or, for a sub-table, a heading), and every row is a
/// key the code accepts.
#[test]
fn every_key_the_code_accepts_is_documented() {
    let (rows, headings) = scenario_rows();
    let mut sections: BTreeSet<String> = rows.iter().map(|r| r.section.clone()).collect();
    sections.extend(headings.iter().cloned());
    for section in &sections {
        let code = accepted(section);
        let mut docs: BTreeSet<String> =
            rows.iter().filter(|r| &r.section == section).map(|r| r.key.clone()).collect();
        // A sub-table documented under its own heading.
        for h in &headings {
            let h = h.trim_end_matches("[]");
            let (parent, child) = h.rsplit_once('.').unwrap_or(("", h));
            if parent == section.as_str() && !h.is_empty() {
                docs.insert(child.to_string());
            }
        }
        assert_eq!(docs, code, "docs/scenario.md [{section}]: documented keys vs the code's");
    }
}

/// Each default cell is the code's default.
#[test]
fn every_default_is_the_codes() {
    let (rows, _) = scenario_rows();
    let defaults = load(&[]).unwrap();
    assert_eq!(defaults, Scenario::default(), "an empty scenario is the defaults");
    let mut checked = 0;
    for r in &rows {
        let what =
            format!("docs/scenario.md {}: default {:?}", full_key(&r.section, &r.key), r.default);
        let got = default_value(&r.section, &r.key);
        let token = first_token(&r.default);
        if token == "required" {
            let sets = match r.section.as_str() {
                "motion.harmonics[]" => {
                    vec!["motion.harmonics=[{ pitch_amplitude_deg = 1 }]".to_string()]
                }
                "vehicle.profile[]" => vec!["vehicle.profile=[{ accel_m_s2 = 1 }]".to_string()],
                s => panic!("{what}: no required keys in [{s}]"),
            };
            let e = load(&sets).unwrap_err();
            assert!(e.contains(&format!("missing field `{}`", r.key)), "{what}: {e}");
        } else if token == "none" {
            assert!(got.is_none(), "{what}: the code's default is {got:?}");
        } else if token == "model:" {
            assert!(got.is_none(), "{what}: the scenario sets {got:?}");
            let (v, unit, _) = doc_number(r.default.split_whitespace().nth(1).unwrap()).unwrap();
            let m = model_value(&r.key);
            assert!((m - v).abs() <= unit / 2.0, "{what}: the model's value is {m}");
        } else if let Some((v, unit, _)) = doc_number(token) {
            match got.as_ref().and_then(|g| g.as_float().or(g.as_integer().map(|i| i as f64))) {
                Some(code) => {
                    assert!((code - v).abs() <= unit / 2.0, "{what}: the code's is {code}")
                }
                // Left out of the serialised scenario at its default: setting the documented
                // value must leave the scenario as it is.
                None => assert_eq!(
                    load(&sets_for(&r.section, &r.key, token)).map(|s| s == probe_base(&r.section)),
                    Ok(true),
                    "{what}"
                ),
            }
        } else {
            let doc: toml::Value = toml::from_str(&format!("v = {token}"))
                .map(|t: toml::Table| t["v"].clone())
                .unwrap_or_else(|e| panic!("{what}: not a value: {e}"));
            match got {
                Some(code) => assert_eq!(code, doc, "{what}"),
                None => assert_eq!(
                    load(&sets_for(&r.section, &r.key, token)).map(|s| s == probe_base(&r.section)),
                    Ok(true),
                    "{what}"
                ),
            }
        }
        checked += 1;
    }
    assert!(checked > 60, "{checked} defaults checked");
}

/// The scenario a section's probe starts from (its context keys set, the key itself not).
fn probe_base(section: &str) -> Scenario {
    match section {
        "vehicle.profile[]" => load(&sets_for(section, "t_s", "0")).unwrap(),
        "motion.harmonics[]" => load(&sets_for(section, "frequency_rad_s", "1")).unwrap(),
        t if table_owner(t).is_some() => {
            load(&[format!("instrument={}", table_owner(t).unwrap())]).unwrap()
        }
        _ => Scenario::default(),
    }
}

/// A range of a number: lower and upper bound, each with whether it is closed and whether
/// it was printed rounded (≈).
#[derive(Debug)]
struct Range {
    lo: Option<(f64, bool, f64, bool)>,
    hi: Option<(f64, bool, f64, bool)>,
}

/// The numeric range an allowed cell starts with, if it starts with one.
fn parse_range(allowed: &str) -> Option<Range> {
    let head = allowed.split(';').next().unwrap().trim();
    let head = head.strip_prefix("integer in ").or(head.strip_prefix("integer ")).unwrap_or(head);
    let bound = |t: &str, closed: bool| doc_number(t).map(|(v, u, a)| (v, closed, u, a));
    if head.starts_with("finite") {
        return Some(Range { lo: None, hi: None });
    }
    for (op, closed) in [("> ", false), ("≥ ", true)] {
        if let Some(t) = head.strip_prefix(op) {
            return Some(Range { lo: Some(bound(first_token(t), closed)?), hi: None });
        }
    }
    let open = head.chars().next()?;
    if open != '[' && open != '(' {
        return None;
    }
    let end = head.find([']', ')'])?;
    let close = head[end..].chars().next()?;
    let (a, b) = head[1..end].split_once(',')?;
    Some(Range { lo: Some(bound(a, open == '[')?), hi: Some(bound(b, close == ']')?) })
}

fn literal(v: f64, integer: bool) -> String {
    if integer {
        format!("{}", v.round() as i64)
    } else if v.is_nan() {
        "nan".into()
    } else {
        format!("{v:e}")
    }
}

/// Each numeric range is the code's: probed at every finite bound (a closed bound passes, an
/// open one fails), just outside it (fails, naming the key) and just inside an open one
/// (passes), and far out on an unbounded side (passes); NaN and ±∞ fail. Quoted alternatives pass and another word fails. Every key
/// whose default is a number has a range.
#[test]
fn every_range_is_the_codes() {
    let (rows, _) = scenario_rows();
    let mut probes = 0;
    for r in &rows {
        let full = full_key(&r.section, &r.key);
        let what = format!("docs/scenario.md {full}: allowed {:?}", r.allowed);
        let default = default_value(&r.section, &r.key);
        let integer = default.as_ref().is_some_and(|d| d.is_integer());
        let numeric = default.as_ref().is_some_and(|d| d.is_float() || d.is_integer())
            || first_token(&r.default) == "model:";
        let probe = |v: f64| {
            let mut sets = sets_for(&r.section, &r.key, &literal(v, integer));
            // The level filter belongs to the electric design, the linkage's keys to the
            // twin-gyro one (the others refuse them).
            if full == "compass.level_filter_s" {
                sets.push("compass.design=\"electric\"".into());
            }
            // The level's lag bounds the time constants from below (τ ≥ 4·T): at its largest
            // T, 10 s, they must be at least 40 s.
            if full == "vertical.level_time_constant_s" {
                sets.push("vertical.fast_erection_time_constant_s=40".into());
            }
            if ["compass.linkage_", "compass.initial_scissor"].iter().any(|k| full.starts_with(k)) {
                sets.push("compass.design=\"twin-gyro\"".into());
            }
            load(&sets)
        };
        let passes = |v: f64| match probe(v) {
            Ok(_) => Ok(()),
            Err(e) if !about(&e, &full) => Ok(()),
            Err(e) => Err(e),
        };
        let fails = |v: f64| match probe(v) {
            Err(e) if about(&e, &full) => Ok(()),
            Err(e) => Err(format!("failed on another key: {e}")),
            Ok(_) => Err("passed".to_string()),
        };
        if r.allowed.trim_start_matches('`').starts_with('"') {
            for alt in r.allowed.split('|') {
                let alt = alt.trim().trim_start_matches('`');
                let Some(word) = alt.strip_prefix('"').and_then(|a| a.split('"').next()) else {
                    break;
                };
                let ok = load(&sets_for(&r.section, &r.key, &format!("{word:?}")));
                assert!(ok.is_ok(), "{what}: {word:?} refused: {ok:?}");
                probes += 1;
            }
            let e = load(&sets_for(&r.section, &r.key, "\"zz-no-such-word\"")).unwrap_err();
            assert!(about(&e, &full), "{what}: {e}");
            continue;
        }
        let Some(range) = parse_range(&r.allowed) else {
            assert!(!numeric, "{what}: a number's allowed cell must start with its range");
            continue;
        };
        if !integer {
            for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                assert_eq!(fails(bad), Ok(()), "{what}: {bad}");
                probes += 1;
            }
        }
        // An unbounded side passes far out, unless the cell names a condition on other keys.
        let far = 1e6;
        for (bound, outward) in [(&range.lo, -1.0), (&range.hi, 1.0)] {
            if bound.is_none() && !r.allowed.contains(';') {
                assert_eq!(passes(outward * far), Ok(()), "{what}: documented unbounded");
                probes += 1;
            }
        }
        for (bound, outward) in [(range.lo, -1.0), (range.hi, 1.0)] {
            let Some((b, closed, unit, approx)) = bound else { continue };
            let step = if integer {
                1.0
            } else if approx {
                unit
            } else {
                1e-9 * b.abs().max(1.0)
            };
            assert_eq!(fails(b + outward * step), Ok(()), "{what}: just outside {b}");
            if approx {
                assert_eq!(passes(b - outward * step), Ok(()), "{what}: just inside {b}");
            } else if closed {
                assert_eq!(passes(b), Ok(()), "{what}: at the closed bound {b}");
            } else {
                assert_eq!(fails(b), Ok(()), "{what}: at the open bound {b}");
                assert_eq!(passes(b - outward * step), Ok(()), "{what}: just inside {b}");
            }
            probes += 3;
        }
    }
    assert!(probes > 150, "{probes} probes");
}

/// The timestep bound's table says in which modes ε and √κ are modes of the loop: exactly
/// those in which a large gain refuses the default timestep.
#[test]
fn the_timestep_table_names_the_modes_the_code_bounds() {
    let text = std::fs::read_to_string(repo("docs/scenario.md")).unwrap();
    for (row, set) in [
        ("| correction (", "correction.epsilon_per_s=300"),
        ("| integral loop (", "correction.integral_gain=1e6"),
    ] {
        let line = text.lines().find(|l| l.starts_with(row)).unwrap_or_else(|| panic!("{row}"));
        let first = &cells(line)[0];
        let named: BTreeSet<&str> = first.split('`').skip(1).step_by(2).collect();
        for mode in Mode::ALL {
            let s = load(&[set.into(), format!("correction.mode={}", mode.as_str())]).unwrap();
            let bound = s.check_timestep(&[]).is_err();
            assert_eq!(
                bound,
                named.contains(mode.as_str()),
                "docs/scenario.md {first:?}: mode {} ({set})",
                mode.as_str()
            );
        }
    }
}

/// GitHub's anchor of a heading: lower case, every character but letters, digits, combining
/// marks, `_`, `-` and spaces dropped, spaces as `-`; a repeated heading gets `-1`, `-2`, ….
fn anchors(markdown: &str) -> BTreeSet<String> {
    let mut seen: std::collections::BTreeMap<String, usize> = Default::default();
    let mut out = BTreeSet::new();
    let mut fence = false;
    for line in markdown.lines() {
        if line.trim_start().starts_with("```") {
            fence = !fence;
            continue;
        }
        if fence || !line.starts_with('#') {
            continue;
        }
        let title = line.trim_start_matches('#');
        if !title.starts_with(' ') {
            continue;
        }
        let slug: String = title
            .trim()
            .to_lowercase()
            .chars()
            // Letters, digits and combining marks (U+0300–U+036F: ψ̇) stay, as on GitHub.
            .filter(|c| c.is_alphanumeric() || matches!(c, '_' | '-' | ' ' | '\u{300}'..='\u{36f}'))
            .map(|c| if c == ' ' { '-' } else { c })
            .collect();
        let n = seen.entry(slug.clone()).or_insert(0);
        out.insert(if *n == 0 { slug.clone() } else { format!("{slug}-{n}") });
        *n += 1;
    }
    out
}

/// The repository paths a text names: `src/…`, `tests/…`, `docs/…`, `models/…`,
/// `scenarios/…` at the start of a word, with an optional `#anchor`.
fn named_paths(text: &str) -> Vec<String> {
    const ROOTS: [&str; 5] = ["src/", "tests/", "docs/", "models/", "scenarios/"];
    let mut out = Vec::new();
    for (i, _) in text.char_indices() {
        if !ROOTS.iter().any(|r| text[i..].starts_with(r)) {
            continue;
        }
        let before = text[..i].chars().next_back();
        if before
            .is_some_and(|c| c.is_alphanumeric() || matches!(c, '/' | '.' | '_' | '-' | '~' | '$'))
        {
            continue;
        }
        let end = text[i..]
            .find(|c: char| {
                !(c.is_ascii_alphanumeric() || matches!(c, '/' | '.' | '_' | '-' | '#' | '*'))
            })
            .map_or(text.len(), |n| i + n);
        let mut p = &text[i..end];
        while p.ends_with(['.', '-', '#']) {
            p = &p[..p.len() - 1];
        }
        out.push(p.to_string());
    }
    out
}

/// The text of a Rust file's comments (`//`, `///`, `//!`), line by line.
fn comments(rust: &str) -> String {
    rust.lines().filter_map(|l| l.split_once("//").map(|(_, c)| c)).collect::<Vec<_>>().join("\n")
}

fn files_under(dir: &std::path::Path, ext: &str, out: &mut Vec<std::path::PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            files_under(&p, ext, out);
        } else if p.extension().is_some_and(|x| x == ext) {
            out.push(p);
        }
    }
}

/// Whether a named path exists: a file or directory, a glob's directory holding a match, or a
/// file with a heading of that anchor.
fn path_problem(named: &str) -> Option<String> {
    let (path, anchor) = match named.split_once('#') {
        Some((p, a)) => (p, Some(a)),
        None => (named, None),
    };
    if let Some((dir, pattern)) = path.rsplit_once('/').filter(|(_, f)| f.contains('*')) {
        let (pre, post) = pattern.split_once('*').unwrap();
        let found = std::fs::read_dir(repo(dir)).ok()?.any(|e| {
            let n = e.unwrap().file_name().to_string_lossy().into_owned();
            n.starts_with(pre) && n.ends_with(post.trim_start_matches('*'))
        });
        return (!found).then(|| format!("{named}: nothing matches"));
    }
    let file = repo(path);
    if !file.exists() {
        return Some(format!("{named}: no such file or directory"));
    }
    let anchor = anchor?;
    let text = std::fs::read_to_string(&file).ok()?;
    (!anchors(&text).contains(anchor)).then(|| format!("{named}: no heading with that anchor"))
}

/// Every path and `docs/…#anchor` that README.md, docs/*.md and the comments of src/ name
/// exists, and every relative Markdown link of docs/*.md and README.md reaches a file and
/// heading.
#[test]
fn every_named_path_and_anchor_exists() {
    let mut sources = vec![repo("README.md")];
    files_under(&repo("docs"), "md", &mut sources);
    let mut rust = Vec::new();
    files_under(&repo("src"), "rs", &mut rust);
    let mut problems = Vec::new();
    let mut checked = 0;
    for file in sources.iter().chain(&rust) {
        let text = std::fs::read_to_string(file).unwrap();
        let rel = file.strip_prefix(repo("")).unwrap().display().to_string();
        let is_md = rel.ends_with(".md");
        let scanned = if is_md { text.clone() } else { comments(&text) };
        for named in named_paths(&scanned) {
            checked += 1;
            if let Some(p) = path_problem(&named) {
                problems.push(format!("{rel}: {p}"));
            }
        }
        if is_md {
            let dir = file.parent().unwrap();
            for link in text.split("](").skip(1) {
                let target = link.split(')').next().unwrap();
                if target.contains("://") || target.starts_with("mailto:") || target.contains(' ') {
                    continue;
                }
                // The Rust API reference exists only on the built site, where `cargo doc`'s
                // output is copied under rust/; the site's strict build checks those links.
                if rel == "docs/rust-api.md" && target.starts_with("rust/") {
                    continue;
                }
                checked += 1;
                let (path, anchor) = target.split_once('#').unwrap_or((target, ""));
                let linked = if path.is_empty() { file.clone() } else { dir.join(path) };
                if !linked.exists() {
                    problems.push(format!("{rel}: link ({target}): no such file"));
                } else if !anchor.is_empty() {
                    let t = std::fs::read_to_string(&linked).unwrap_or_default();
                    if !anchors(&t).contains(anchor) {
                        problems
                            .push(format!("{rel}: link ({target}): no heading with that anchor"));
                    }
                }
            }
        }
    }
    assert!(
        problems.is_empty(),
        "{} of {checked} named paths and links:\n{}",
        problems.len(),
        problems.join("\n")
    );
    assert!(checked > 200, "{checked} paths and links checked");
}

/// The anchor rule on headings of the kinds the docs have.
#[test]
fn anchors_as_github_renders_them() {
    let a = anchors(
        "# gyro-rig\n## The model (`models/directional_gyro.xml`)\n## [sim]\n```sh\n# not a heading\n```\n\
         ## Exit codes\n## Exit codes\n### Installing `rig`\n## Turns: ψ̇ and the bank\n",
    );
    let want = [
        "gyro-rig",
        "the-model-modelsdirectional_gyroxml",
        "sim",
        "exit-codes",
        "exit-codes-1",
        "installing-rig",
        "turns-ψ̇-and-the-bank",
    ];
    assert_eq!(a, want.iter().map(|s| s.to_string()).collect(), "{a:?}");
}

/// The timestep bound's table gives each mode's value for the defaults and the built-in model,
/// and the largest timestep they allow.
#[test]
fn the_timestep_tables_values_are_the_models() {
    let text = std::fs::read_to_string(repo("docs/scenario.md")).unwrap();
    let g = gyro_rig::instruments::directional_gyro::physics::plant::Plant::new(
        &Scenario::default().resolve().plant,
    )
    .unwrap()
    .gyro;
    let d = Scenario::default();
    let kappa = d.correction.integral_gain.per_s2();
    let modes: [(&str, Option<f64>); 7] = [
        ("rotor nutation", Some(g.nutation_rad_s)),
        ("pendulum", Some(g.pendulum_freq_rad_s)),
        ("spin servo", Some(g.spin_servo_kv_n_m_s_rad / g.rotor_spin_inertia_kg_m2)),
        // A constant of the deck drive (src/physics/plant.rs), not a model or scenario value.
        ("deck drive", None),
        ("rolling", Some(d.motion.frequency_rad_s)),
        ("correction", Some(d.correction.epsilon_per_s)),
        ("integral loop", Some(kappa.sqrt())),
    ];
    let mut rows = 0;
    for line in text.lines().filter(|l| l.starts_with('|')) {
        let c = cells(line);
        let Some((_, code)) = modes.iter().find(|(m, _)| c[0].starts_with(m)) else { continue };
        rows += 1;
        let Some(code) = code else { continue };
        let (v, unit, _) = doc_number(first_token(&c[2])).unwrap_or_else(|| panic!("{line}"));
        assert!(
            (code - v).abs() <= unit / 2.0,
            "docs/scenario.md {:?}: the code's is {code}",
            c[0]
        );
    }
    assert_eq!(rows, modes.len(), "docs/scenario.md: the timestep table's rows");
    let dt_ms = 0.5 / g.nutation_rad_s * 1e3;
    let shown = format!("dt ≤ 0.5/{:.1} = {:.3} ms", g.nutation_rad_s, dt_ms);
    assert!(text.contains(&shown), "docs/scenario.md says the bound as {shown:?}");
}

/// Every page of docs/ and the README is in the site's nav (mkdocs.yml) once, the nav names no
/// page that does not exist, and the contents page (docs/README.md) links every other page.
#[test]
fn every_page_is_on_the_site_and_in_the_contents() {
    let pages = site_pages();
    let mut nav = nav_pages();
    let listed = nav.len();
    nav.sort();
    nav.dedup();
    assert_eq!(nav.len(), listed, "mkdocs.yml's nav names a page twice");
    assert_eq!(nav, pages, "mkdocs.yml's nav (left) against README.md and docs/*.md (right)");
    let contents = std::fs::read_to_string(repo("docs/README.md")).unwrap();
    let missing: Vec<&String> = pages
        .iter()
        .filter_map(|p| p.strip_prefix("docs/").map(|name| (p, name)))
        .filter(|(_, name)| *name != "README.md" && !contents.contains(&format!("]({name})")))
        .map(|(p, _)| p)
        .collect();
    assert!(missing.is_empty(), "docs/README.md does not link {missing:?}");
    assert!(contents.contains("](../README.md)"), "docs/README.md links the landing page");
}
