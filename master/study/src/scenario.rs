//! Scenario files (`aerostat run --scenario FILE`) and the `[[event]]` table of study files:
//! TOML for the events of [`cosim_core::scenario`].
//!
//! ```toml
//! [[event]]
//! name = "fan 1 fails"                 # optional; default: the variable
//! at = 43200.0                         # s; or: when = "Thermal.superpressure > 1500"
//! variable = "AzimuthDrive.fan1_failed"
//! action = "set"                       # set (default), override or clear
//! value = true                         # parsed by the variable's type; none for clear
//! ```

use anyhow::{anyhow, bail, Context, Result};
use cosim_core::scenario::{Action, Event, Trigger};
use serde::Deserialize;
use std::path::Path;

/// One `[[event]]` table as written.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct EventSpec {
    #[serde(default)]
    pub name: Option<String>,
    #[serde(default)]
    pub at: Option<f64>,
    #[serde(default)]
    pub when: Option<String>,
    #[serde(default)]
    pub action: Option<String>,
    pub variable: String,
    #[serde(default)]
    pub value: Option<toml::Value>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ScenarioFile {
    #[serde(default)]
    #[allow(dead_code)]
    description: String,
    #[serde(default, rename = "event")]
    events: Vec<EventSpec>,
}

/// A TOML value as the text [`cosim_core::system::Value::parse`] reads.
fn value_text(v: &toml::Value) -> Option<String> {
    Some(match v {
        toml::Value::Integer(i) => i.to_string(),
        toml::Value::Float(x) => format!("{x:?}"),
        toml::Value::Boolean(b) => b.to_string(),
        toml::Value::String(s) => s.clone(),
        _ => return None,
    })
}

/// The events of `specs`, written in `origin` (a file name, for messages).
pub fn events(specs: &[EventSpec], origin: &str) -> Result<Vec<Event>> {
    specs
        .iter()
        .enumerate()
        .map(|(i, s)| {
            let at = format!("{origin} [[event]] {}", i + 1);
            let trigger = match (s.at, &s.when) {
                (Some(t), None) => Trigger::At(t),
                (None, Some(w)) => Trigger::When(w.clone()),
                (Some(t), Some(w)) => bail!("{at}: at = {t} and when = {w:?}: give one of the two"),
                (None, None) => bail!("{at}: give `at = <time in s>` or `when = \"<condition>\"`"),
            };
            let action = match &s.action {
                None => Action::Set,
                Some(a) => a.parse().map_err(|e: String| anyhow!("{at}: action = {a:?}: {e}"))?,
            };
            let value = match &s.value {
                None => None,
                Some(v) => {
                    Some(value_text(v).ok_or_else(|| anyhow!("{at}: value = {v}: a number, boolean or string"))?)
                }
            };
            Ok(Event {
                name: s.name.clone().unwrap_or_else(|| s.variable.clone()),
                origin: at,
                trigger,
                action,
                variable: s.variable.clone(),
                value,
            })
        })
        .collect()
}

/// Reads a scenario file: `[[event]]` tables (and an optional `description`).
pub fn load(path: &Path) -> Result<Vec<Event>> {
    let text = std::fs::read_to_string(path).with_context(|| format!("reading the scenario {}", path.display()))?;
    let file: ScenarioFile = toml::from_str(&text).with_context(|| format!("scenario {}", path.display()))?;
    events(&file.events, &path.display().to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<Vec<Event>> {
        let f: ScenarioFile = toml::from_str(text)?;
        events(&f.events, "s.toml")
    }

    #[test]
    fn events_parse_with_their_defaults_and_bad_tables_name_the_key() {
        let e = parse(
            "[[event]]\nat = 43200\nvariable = \"A.fan1_failed\"\nvalue = true\n\
             [[event]]\nname = \"hot\"\nwhen = \"T.p > 1500\"\naction = \"override\"\nvariable = \"B.u\"\nvalue = 2.5\n",
        )
        .unwrap();
        assert_eq!(e[0].trigger, Trigger::At(43200.0));
        assert_eq!(
            (e[0].action, e[0].name.as_str(), e[0].value.as_deref()),
            (Action::Set, "A.fan1_failed", Some("true"))
        );
        assert_eq!(e[1].trigger, Trigger::When("T.p > 1500".into()));
        assert_eq!((e[1].action, e[1].value.as_deref()), (Action::Override, Some("2.5")));
        let err = parse("[[event]]\nat = 1\nwhen = \"x\"\nvariable = \"A.b\"\n").unwrap_err().to_string();
        assert!(err.contains("s.toml [[event]] 1") && err.contains("give one of the two"), "{err}");
        let err = parse("[[event]]\nat = 1\naction = \"toggle\"\nvariable = \"A.b\"\n").unwrap_err().to_string();
        assert!(err.contains("action = \"toggle\""), "{err}");
        let err = format!("{:#}", parse("[[event]]\nat = 1\nvariabel = \"A.b\"\n").unwrap_err());
        assert!(err.contains("variabel"), "{err}");
    }
}
