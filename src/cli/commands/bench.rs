//! `rig bench`: the scenario's instrument's bench (`Instrument::bench`); one without is
//! refused with its own reason.

use crate::base::error::RigError;
use crate::cli::args::ScenarioArgs;
use crate::cli::commands::exit::load;
use crate::config::scenario;
use crate::instrument::bench::BenchOptions;

/// `rig bench`.
pub fn bench_cmd(which: &ScenarioArgs, json: bool, opts: BenchOptions) -> Result<i32, RigError> {
    let (s, origin) = load(which, Some("positional"))?;
    let it = crate::instruments::require(&s, "rig bench", &origin, |i| i.bench().map(|_| ()))?;
    let bench = it.bench().expect("checked just before");
    let r = bench.run(&s, &opts).map_err(|e| scenario::with_origin(&origin, e))?;
    if json {
        println!("{}", r.json);
    } else {
        print!("{}", r.table);
    }
    Ok(0)
}
