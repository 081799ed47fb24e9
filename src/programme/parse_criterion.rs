//! Reading one `[[test.criterion]]`: the field, the comparison and limit in its unit, or the
//! closed form or target with a percentage, the statistic, the source and an expected failure.

use super::parse::{allowed, bad};
use super::spec::*;
use super::units;
use crate::base::error::RigError;
use serde::Deserialize;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct FileCriterion {
    name: Option<String>,
    field: String,
    comparison: Option<String>,
    limit: Option<f64>,
    unit: Option<String>,
    within_percent: Option<f64>,
    closed_form: Option<String>,
    target: Option<f64>,
    statistic: Option<String>,
    source: Option<String>,
    #[serde(default)]
    note: String,
    expected_to_fail: Option<String>,
}

pub(super) fn criterion(
    origin: &str,
    test: &str,
    k: usize,
    c: FileCriterion,
    (kind, instrument): (Kind, &dyn crate::instrument::Instrument),
    test_xfail: &Option<String>,
) -> Result<Criterion, RigError> {
    let key = |s: &str| format!("criterion[{k}].{s}");
    let part = instrument.part();
    if !part.fields.contains(&c.field.as_str()) {
        return Err(bad(
            origin,
            test,
            &key("field"),
            &format!("{:?}", c.field),
            &format!(
                "not a field a criterion can judge for instrument = \"{}\" (allowed: {})",
                part.name,
                part.fields.join(", ")
            ),
        ));
    }
    let (field_unit, unit_name) = units::of_field(&c.field);
    let statistic = match c.statistic.as_deref() {
        None => {
            if kind == Kind::MonteCarlo {
                Statistic::Mean
            } else {
                Statistic::Each
            }
        }
        Some(s) => {
            Statistic::ALL.iter().find(|(n, _)| *n == s).map(|(_, v)| *v).ok_or_else(|| {
                bad(
                    origin,
                    test,
                    &key("statistic"),
                    &format!("{s:?}"),
                    &format!("unknown statistic (allowed: {})", allowed(&Statistic::ALL)),
                )
            })?
        }
    };
    if kind == Kind::Single && statistic != Statistic::Each {
        return Err(bad(
            origin,
            test,
            &key("statistic"),
            &format!("{:?}", statistic.as_str()),
            "a test of one run has no statistics: give a sweep or monte_carlo set, or leave statistic out",
        ));
    }
    let finite = |name: &str, v: f64| -> Result<f64, RigError> {
        if v.is_finite() {
            Ok(v)
        } else {
            Err(bad(origin, test, &key(name), &v.to_string(), "must be a finite number"))
        }
    };
    let unit_of = |given_unit: &str| -> Result<units::Unit, RigError> {
        let u = units::parse(given_unit).ok_or_else(|| {
            bad(
                origin,
                test,
                &key("unit"),
                &format!("{given_unit:?}"),
                &format!("unknown unit (accepted: {})", units::ACCEPTED),
            )
        })?;
        if u.dimension != field_unit.dimension {
            return Err(bad(
                origin,
                test,
                &key("unit"),
                &format!("{given_unit:?}"),
                &format!(
                    "is {} but {} ({unit_name}) is {}",
                    u.dimension.name(),
                    c.field,
                    field_unit.dimension.name()
                ),
            ));
        }
        Ok(u)
    };
    let positive_percent = |pct: f64| {
        if pct.is_finite() && pct > 0.0 {
            Ok(())
        } else {
            Err(bad(
                origin,
                test,
                &key("within_percent"),
                &pct.to_string(),
                "must be a finite number above 0",
            ))
        }
    };
    // A closed form the criterion names: one of the part's, in the field's unit.
    let reference_of = |r: &str| -> Result<String, RigError> {
        if !part.references.contains(&r) {
            return Err(bad(
                origin,
                test,
                &key("closed_form"),
                &format!("{r:?}"),
                &format!(
                    "not a closed form of the summary (allowed: {})",
                    part.references.join(", ")
                ),
            ));
        }
        if units::of_field(r).0.dimension != field_unit.dimension {
            return Err(bad(
                origin,
                test,
                &key("closed_form"),
                &format!("{r:?}"),
                &format!("is not in the unit of {} ({unit_name})", c.field),
            ));
        }
        Ok(r.to_string())
    };
    let check = match (c.comparison, c.limit, c.within_percent) {
        (None, None, Some(pct)) if c.target.is_some() => {
            positive_percent(pct)?;
            if c.closed_form.is_some() {
                return Err(bad(
                    origin,
                    test,
                    &key("closed_form"),
                    "…",
                    "give target or closed_form, not both",
                ));
            }
            let given_target = finite("target", c.target.expect("matched"))?;
            if given_target == 0.0 {
                return Err(bad(
                    origin,
                    test,
                    &key("target"),
                    "0",
                    "a percentage of 0 says nothing: give comparison and limit instead",
                ));
            }
            let given_unit = c.unit.clone().unwrap_or_else(|| unit_name.to_string());
            let u = unit_of(&given_unit)?;
            Check::Near {
                target: given_target * u.si / field_unit.si,
                within_percent: pct,
                given_target,
                given_unit,
            }
        }
        (Some(cmp), Some(limit), None) => {
            let comparison = Comparison::ALL
                .iter()
                .find(|(n, _)| *n == cmp.trim())
                .map(|(_, v)| *v)
                .ok_or_else(|| {
                    bad(
                        origin,
                        test,
                        &key("comparison"),
                        &format!("{cmp:?}"),
                        &format!("unknown comparison (allowed: {})", allowed(&Comparison::ALL)),
                    )
                })?;
            let given_unit = c.unit.clone().unwrap_or_else(|| unit_name.to_string());
            let u = unit_of(&given_unit)?;
            let limit = finite("limit", limit)?;
            // With a closed form, the limit is on the deviation from it.
            let from = c.closed_form.as_deref().map(&reference_of).transpose()?;
            Check::Limit {
                comparison,
                limit: limit * u.si / field_unit.si,
                given_limit: limit,
                given_unit,
                from,
            }
        }
        (None, None, Some(pct)) => {
            positive_percent(pct)?;
            if c.unit.is_some() {
                return Err(bad(
                    origin,
                    test,
                    &key("unit"),
                    &format!("{:?}", c.unit.unwrap_or_default()),
                    "a closed-form criterion is in percent of the closed form: no unit",
                ));
            }
            let reference = match c.closed_form.as_deref() {
                Some(r) => reference_of(r)?,
                None => instrument.default_reference(&c.field).ok_or_else(|| {
                    bad(
                        origin,
                        test,
                        &key("field"),
                        &format!("{:?}", c.field),
                        "has no closed form of the same name: give closed_form = \"analytic.…\"",
                    )
                })?,
            };
            if units::of_field(&reference).0.dimension != field_unit.dimension {
                return Err(bad(
                    origin,
                    test,
                    &key("closed_form"),
                    &format!("{reference:?}"),
                    &format!("is not in the unit of {} ({unit_name})", c.field),
                ));
            }
            Check::ClosedForm { reference, within_percent: pct }
        }
        (cmp, limit, pct) => {
            let given: Vec<&str> = [
                (cmp.is_some(), "comparison"),
                (limit.is_some(), "limit"),
                (pct.is_some(), "within_percent"),
            ]
            .into_iter()
            .filter_map(|(b, n)| b.then_some(n))
            .collect();
            return Err(bad(
                origin,
                test,
                &format!("criterion[{k}]"),
                &format!("{{{}}}", given.join(", ")),
                "give either comparison and limit (and unit), or within_percent (against the closed form, or a target)",
            ));
        }
    };
    let source = c
        .source
        .map(|s| {
            SourceKind::ALL.iter().find(|(n, _)| *n == s).map(|(_, v)| *v).ok_or_else(|| {
                bad(
                    origin,
                    test,
                    &key("source"),
                    &format!("{s:?}"),
                    &format!("unknown source (allowed: {})", allowed(&SourceKind::ALL)),
                )
            })
        })
        .transpose()?;
    let expected_to_fail = c.expected_to_fail.or_else(|| test_xfail.clone());
    if expected_to_fail.as_deref().is_some_and(|r| r.trim().is_empty()) {
        return Err(bad(
            origin,
            test,
            &key("expected_to_fail"),
            "\"\"",
            "give the reason it is expected to fail",
        ));
    }
    // A default name says what is compared; a given one is kept as written.
    let name = c.name.unwrap_or_else(|| {
        let base = if statistic == Statistic::Each {
            c.field.clone()
        } else {
            format!("{} {}", statistic.as_str(), c.field)
        };
        match &check {
            Check::ClosedForm { .. } => format!("{base} vs closed form"),
            Check::Near { given_target, given_unit, .. } => {
                format!("{base} near {given_target} {given_unit}")
            }
            Check::Limit { .. } => base,
        }
    });
    Ok(Criterion {
        name,
        field: c.field,
        unit: unit_name.to_string(),
        statistic,
        check,
        source,
        note: c.note,
        expected_to_fail,
    })
}
