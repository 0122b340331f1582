//! The XML writer both description generators use, and the parts of the description FMI 2.0
//! and 3.0 write alike (`UnitDefinitions`).

use crate::{units, Variable};
use quick_xml::events::{BytesEnd, BytesStart, Event};
use quick_xml::Writer;
use sha2::{Digest, Sha256};
use std::collections::BTreeSet;

/// Formats a float so that it reads back to the same bits (xs:double syntax).
pub(crate) fn fmt_f64(x: f64) -> String {
    format!("{x:?}")
}

pub(crate) fn bool_str(b: bool) -> &'static str {
    if b {
        "true"
    } else {
        "false"
    }
}

pub(crate) struct Xml {
    pub(crate) w: Writer<Vec<u8>>,
}

impl Xml {
    pub(crate) fn new() -> Self {
        Xml { w: Writer::new_with_indent(Vec::new(), b' ', 2) }
    }
    pub(crate) fn open(&mut self, tag: &str, attrs: &[(&str, String)]) {
        let mut e = BytesStart::new(tag);
        for (k, v) in attrs {
            e.push_attribute((*k, v.as_str()));
        }
        self.w.write_event(Event::Start(e)).expect("writing to a Vec cannot fail");
    }
    pub(crate) fn empty(&mut self, tag: &str, attrs: &[(&str, String)]) {
        let mut e = BytesStart::new(tag);
        for (k, v) in attrs {
            e.push_attribute((*k, v.as_str()));
        }
        self.w.write_event(Event::Empty(e)).expect("writing to a Vec cannot fail");
    }
    pub(crate) fn close(&mut self, tag: &str) {
        self.w.write_event(Event::End(BytesEnd::new(tag))).expect("writing to a Vec cannot fail");
    }
}

/// `<UnitDefinitions>` of the units `vars` use directly or through a declared type, and
/// `extra` ones, in the unit table's order (deterministic); returns the declared types used.
pub(crate) fn unit_definitions(x: &mut Xml, vars: &[Variable], extra: &[&'static str]) -> BTreeSet<&'static str> {
    let mut used_units: BTreeSet<&str> = extra.iter().copied().collect();
    let mut used_types = BTreeSet::new();
    for v in vars {
        if let Some(u) = &v.unit {
            used_units.insert(u.as_str());
        }
        if let Some(t) = &v.declared_type {
            let st = units::find_simple_type(t).expect("checked by check_declarations");
            used_types.insert(st.name);
            used_units.insert(st.unit);
        }
    }
    if !used_units.is_empty() {
        x.open("UnitDefinitions", &[]);
        for u in units::UNITS.iter().filter(|u| used_units.contains(u.name)) {
            x.open("Unit", &[("name", u.name.into())]);
            let names = ["kg", "m", "s", "A", "K", "mol", "cd", "rad"];
            let mut attrs: Vec<(&str, String)> =
                names.iter().zip(u.exponents).filter(|(_, e)| *e != 0).map(|(n, e)| (*n, e.to_string())).collect();
            let factor = units::unit_factor(u.name) * u.factor;
            if factor != 1.0 {
                attrs.push(("factor", fmt_f64(factor)));
            }
            if u.offset != 0.0 {
                attrs.push(("offset", fmt_f64(u.offset)));
            }
            x.empty("BaseUnit", &attrs);
            for (dn, df, doff) in u.display_units {
                let mut a = vec![("name", dn.to_string()), ("factor", fmt_f64(*df))];
                if *doff != 0.0 {
                    a.push(("offset", fmt_f64(*doff)));
                }
                x.empty("DisplayUnit", &a);
            }
            x.close("Unit");
        }
        x.close("UnitDefinitions");
    }
    used_types
}

/// A UUID-formatted SHA-256 digest of a description written with an empty GUID / token, so
/// that any change of interface changes it (the FMI 2.0 `guid`, the FMI 3.0 `instantiationToken`).
pub(crate) fn digest_uuid(body: &str) -> String {
    let digest = Sha256::digest(body.as_bytes());
    let h: String = digest.iter().take(16).map(|b| format!("{b:02x}")).collect();
    format!("{{{}-{}-{}-{}-{}}}", &h[0..8], &h[8..12], &h[12..16], &h[16..20], &h[20..32])
}
