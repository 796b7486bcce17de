//! `modelDescription.xml` and the checks of variable tables.

use crate::lag::Lag;
use fmi_layer::{
    model_description, param, validate_variables, variable, Causality, FmiVersion, Log, Model, Scalar, VarType,
    Variable, LOG_CATEGORIES,
};

/// An XML element; text content must be whitespace.
#[derive(Debug)]
struct Element {
    name: String,
    attrs: Vec<(String, String)>,
    children: Vec<Element>,
}

impl Element {
    fn attr(&self, name: &str) -> Option<&str> {
        self.attrs.iter().find(|(n, _)| n == name).map(|(_, v)| v.as_str())
    }
    fn all(&self, name: &str) -> Vec<&Element> {
        self.children.iter().filter(|e| e.name == name).collect()
    }
    #[track_caller]
    fn child(&self, name: &str) -> &Element {
        match self.all(name).as_slice() {
            [one] => one,
            other => panic!("{} has {} <{name}>", self.name, other.len()),
        }
    }
    fn names(&self) -> Vec<&str> {
        self.children.iter().map(|e| e.name.as_str()).collect()
    }
}

/// A strict little parser for the subset of XML the layer writes: it panics
/// on anything not well-formed (unbalanced tags, bad entities, `<` in
/// values, duplicate attributes, text content).
struct Parser<'a> {
    s: &'a str,
}

impl Parser<'_> {
    fn skip_ws(&mut self) {
        self.s = self.s.trim_start();
    }
    #[track_caller]
    fn expect(&mut self, token: &str) {
        self.s = self.s.strip_prefix(token).unwrap_or_else(|| panic!("expected {token:?} at {:.40?}", self.s));
    }
    fn name(&mut self) -> String {
        let end = self.s.find(|c: char| !(c.is_ascii_alphanumeric() || c == '_' || c == ':')).unwrap_or(self.s.len());
        assert!(end > 0, "expected a name at {:.40?}", self.s);
        let (name, rest) = self.s.split_at(end);
        self.s = rest;
        name.to_string()
    }
    fn value(&mut self) -> String {
        self.expect("\"");
        let end = self.s.find('"').expect("unterminated attribute");
        let (raw, rest) = self.s.split_at(end);
        self.s = &rest[1..];
        assert!(!raw.contains('<'), "< in {raw:?}");
        let mut out = String::new();
        let mut parts = raw.split('&');
        out.push_str(parts.next().unwrap());
        for part in parts {
            let (entity, tail) = part.split_once(';').unwrap_or_else(|| panic!("bad entity in {raw:?}"));
            out.push(match entity {
                "amp" => '&',
                "lt" => '<',
                "gt" => '>',
                "quot" => '"',
                "apos" => '\'',
                e => e.strip_prefix('#').and_then(|n| n.parse().ok()).and_then(char::from_u32).expect(e),
            });
            out.push_str(tail);
        }
        out
    }
    fn element(&mut self) -> Element {
        self.skip_ws();
        self.expect("<");
        let name = self.name();
        let mut attrs: Vec<(String, String)> = Vec::new();
        loop {
            self.skip_ws();
            if self.s.starts_with("/>") {
                self.expect("/>");
                return Element { name, attrs, children: Vec::new() };
            }
            if self.s.starts_with('>') {
                break;
            }
            let attr = self.name();
            assert!(attrs.iter().all(|(n, _)| *n != attr), "duplicate {attr}");
            self.expect("=");
            let value = self.value();
            attrs.push((attr, value));
        }
        self.expect(">");
        let mut children = Vec::new();
        loop {
            self.skip_ws();
            if self.s.starts_with("</") {
                self.expect("</");
                assert_eq!(self.name(), name, "mismatched end tag");
                self.expect(">");
                return Element { name, attrs, children };
            }
            children.push(self.element());
        }
    }
}

fn parse(xml: &str) -> Element {
    let mut p = Parser { s: xml };
    p.expect("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    let root = p.element();
    assert!(p.s.trim().is_empty(), "trailing {:?}", p.s);
    root
}

#[test]
fn lag_description() {
    validate_variables::<Lag>().unwrap();
    let root = parse(&model_description::<Lag>(FmiVersion::Fmi2, Some("2026-01-02T03:04:05Z")));
    assert_eq!(root.name, "fmiModelDescription");
    for (attr, value) in [
        ("fmiVersion", "2.0"),
        ("modelName", "lag"),
        ("guid", fmi_layer::guid::<Lag>().as_str()),
        ("description", Lag::DESCRIPTION),
        ("version", "1.2.3"),
        ("author", Lag::ABOUT.author),
        ("license", Lag::ABOUT.license),
        ("generationTool", concat!("fmi2-rs ", env!("CARGO_PKG_VERSION"))),
        ("generationDateAndTime", "2026-01-02T03:04:05Z"),
        ("variableNamingConvention", "structured"),
        ("numberOfEventIndicators", "0"),
    ] {
        assert_eq!(root.attr(attr), Some(value), "{attr}");
    }
    let order =
        ["CoSimulation", "UnitDefinitions", "LogCategories", "DefaultExperiment", "ModelVariables", "ModelStructure"];
    assert_eq!(root.names(), order, "schema order");

    let cs = root.child("CoSimulation");
    for (attr, value) in [
        ("modelIdentifier", "lag"),
        ("canHandleVariableCommunicationStepSize", "true"),
        ("canInterpolateInputs", "false"),
        ("maxOutputDerivativeOrder", "0"),
        ("canRunAsynchronuously", "false"),
        ("canNotUseMemoryManagementFunctions", "true"),
        ("canGetAndSetFMUstate", "true"),
        ("canSerializeFMUstate", "true"),
        ("providesDirectionalDerivative", "false"),
    ] {
        assert_eq!(cs.attr(attr), Some(value), "{attr}");
    }

    let units = root.child("UnitDefinitions").all("Unit");
    assert_eq!(units.iter().map(|u| u.attr("name").unwrap()).collect::<Vec<_>>(), ["m", "s"]);
    assert_eq!(units[0].child("BaseUnit").attrs, [("m".to_string(), "1".to_string())]);
    assert_eq!(units[1].child("BaseUnit").attrs, [("s".to_string(), "1".to_string())]);

    let categories: Vec<(&str, &str)> = root
        .child("LogCategories")
        .all("Category")
        .iter()
        .map(|c| (c.attr("name").unwrap(), c.attr("description").unwrap()))
        .collect();
    assert_eq!(categories, LOG_CATEGORIES);

    let experiment = root.child("DefaultExperiment");
    assert_eq!(
        [experiment.attr("startTime"), experiment.attr("stopTime"), experiment.attr("stepSize")],
        [Some("0"), Some("5"), Some("0.001")]
    );

    let vars = root.child("ModelVariables").all("ScalarVariable");
    assert_eq!(vars.len(), Lag::VARIABLES.len());
    for (vr, v) in vars.iter().enumerate() {
        assert_eq!(v.attr("valueReference"), Some(vr.to_string().as_str()));
        assert_eq!(v.attr("name"), Some(Lag::VARIABLES[vr].name));
        assert_eq!(v.children.len(), 1);
    }
    let shape = |vr: usize| {
        let v = vars[vr];
        let ty = &v.children[0];
        let a = |e: &Element, n| e.attr(n).map(str::to_string);
        (
            [a(v, "causality"), a(v, "variability"), a(v, "initial")],
            ty.name.as_str(),
            [a(ty, "unit"), a(ty, "min"), a(ty, "max"), a(ty, "start")],
        )
    };
    let s = |x: &str| Some(x.to_string());
    assert_eq!(shape(0), ([s("parameter"), s("fixed"), s("exact")], "Real", [s("s"), s("0.001"), s("1000"), s("1")]));
    assert_eq!(shape(1), ([s("input"), s("continuous"), None], "Real", [s("m"), s("-10"), s("10"), s("0")]));
    assert_eq!(shape(2), ([s("output"), s("continuous"), s("calculated")], "Real", [s("m"), None, None, None]));
    assert_eq!(shape(3), ([s("parameter"), s("fixed"), s("exact")], "Integer", [None, s("1"), s("100"), s("1")]));
    assert_eq!(shape(4), ([s("parameter"), s("fixed"), s("exact")], "Boolean", [None, None, None, s("false")]));
    assert_eq!(shape(6), ([s("output"), s("discrete"), s("calculated")], "Integer", [None, None, None, None]));
    assert_eq!(shape(7), ([s("input"), s("discrete"), None], "Boolean", [None, None, None, s("false")]));
    assert_eq!(vars[0].attr("description"), Some("time constant"));

    let structure = root.child("ModelStructure");
    assert_eq!(structure.names(), ["Outputs", "InitialUnknowns"]);
    let unknowns = |e: &Element| -> Vec<(Option<String>, Option<String>)> {
        e.all("Unknown")
            .iter()
            .map(|u| (u.attr("index").map(str::to_string), u.attr("dependencies").map(str::to_string)))
            .collect()
    };
    assert_eq!(unknowns(structure.child("Outputs")), [(s("3"), s("")), (s("7"), s(""))]);
    assert_eq!(unknowns(structure.child("InitialUnknowns")), [(s("3"), s("")), (s("7"), s(""))]);
}

/// A model whose only content is the variable table `TABLES[K]`.
struct Table<const K: usize>;

const fn real(name: &'static str, start: fn(usize) -> f64, units: &'static [&'static str]) -> Variable {
    param(name, 1, units, start, "")
}
const fn typed(ty: VarType, start: fn(usize) -> f64) -> Variable {
    variable("x", ty, Causality::Parameter, 1, &[], "").start(start)
}

const TABLES: [(&[Variable], &str); 10] = [
    (&[real("a", |_| 0.0, &[]), real("a", |_| 0.0, &[])], "variable `a`: the name is used twice"),
    (&[real("", |_| 0.0, &[])], "empty name"),
    (&[real("a", |_| 2.0, &[]).min(0.0).max(1.0)], "start = 2.0 of component 1 is outside min/max"),
    (&[real("a", |_| 0.5, &[]).min(1.0).max(0.0)], "min = 1.0 > max = 0.0"),
    (&[real("a", |_| 0.0, &["furlong"])], "unit \"furlong\" is not in the unit catalogue Model::UNITS"),
    (&[real("a", |_| f64::NAN, &[])], "start = NaN is not a valid Real value"),
    (&[typed(VarType::Integer, |_| 0.5)], "start = 0.5 is not a valid Integer value"),
    (&[typed(VarType::Integer, |_| 0.0).min(-3e9)], "min = -3000000000.0 is not a valid Integer value"),
    (&[typed(VarType::Boolean, |_| 0.0).min(0.0)], "a Boolean has start 0 or 1 and no min/max"),
    (
        &[fmi_layer::output("y", 2, &[], "").feedthrough("u"), fmi_layer::input("u", 3, &[], "")],
        "feedthrough from `u`: needs an output and an input of the same size",
    ),
];

/// A model that only declares the variables `$table` (`K` picks one): for the
/// checks of a declaration, which run before anything is stepped.
macro_rules! declaration_only {
    ($name:ident, $id:literal, $table:expr) => {
        impl<const K: usize> Model for $name<K> {
            const MODEL_IDENTIFIER: &'static str = $id;
            const VERSION: &'static str = "0";
            const ABOUT: fmi_layer::About = fmi_layer::About { author: "", copyright: "", license: "" };
            const UNITS: &'static [fmi_layer::Unit] = crate::lag::UNITS;
            const DEFAULT_STOP_TIME: f64 = 1.0;
            const DEFAULT_STEP: f64 = 1e-3;
            const DESCRIPTION: &'static str = "";
            const VARIABLES: &'static [Variable] = $table;
            fn scalars() -> &'static [Scalar] {
                &[]
            }
            fn new() -> Self {
                $name
            }
            fn initialize(&mut self, _: &mut [f64], _: f64, _: &mut dyn Log) -> Result<(), String> {
                Ok(())
            }
            fn do_step(&mut self, _: &mut [f64], _: f64, _: f64, _: &mut dyn Log) -> Result<(), String> {
                Ok(())
            }
            fn serialize(&self, _: &mut Vec<u8>) {}
            fn deserialize(&mut self, _: &[f64], _: &[u8], _: &fmi_layer::Restoring) -> Result<(), String> {
                Ok(())
            }
        }
    };
}

declaration_only!(Table, "table", TABLES[K].0);

#[test]
fn invalid_tables_are_rejected() {
    let results = [
        validate_variables::<Table<0>>(),
        validate_variables::<Table<1>>(),
        validate_variables::<Table<2>>(),
        validate_variables::<Table<3>>(),
        validate_variables::<Table<4>>(),
        validate_variables::<Table<5>>(),
        validate_variables::<Table<6>>(),
        validate_variables::<Table<7>>(),
        validate_variables::<Table<8>>(),
        validate_variables::<Table<9>>(),
    ];
    for (result, (_, part)) in results.iter().zip(&TABLES) {
        let e = result.as_ref().unwrap_err();
        assert!(e.contains(part), "{e:?} does not contain {part:?}");
    }
    let log = crate::harness::Log::default();
    let functions = crate::harness::callbacks(&log, true);
    let c = unsafe {
        fmi_layer::fmi2::instantiate::<Table<0>>(
            c"t".as_ptr(),
            1,
            c"table".as_ptr(),
            std::ptr::null(),
            &functions,
            0,
            0,
        )
    };
    assert!(c.is_null());
    assert!(log.lock().unwrap()[0].text.starts_with("fmi2Instantiate: variable `a`: the name is used twice"));
    let panic = std::panic::catch_unwind(|| model_description::<Table<2>>(FmiVersion::Fmi2, None)).unwrap_err();
    assert!(panic.downcast_ref::<String>().unwrap().contains("invalid declarations of model table"));
}

/// Declarations that differ in one thing each from the first.
const GUID_TABLES: [&[Variable]; 5] = [
    &[real("a", |_| 1.0, &["m"]), real("b", |_| 2.0, &[])],
    &[real("a", |_| 1.0, &["m"]), real("c", |_| 0.0, &[]), real("b", |_| 2.0, &[])],
    &[real("a", |_| 1.5, &["m"]), real("b", |_| 2.0, &[])],
    &[real("a", |_| 1.0, &["s"]), real("b", |_| 2.0, &[])],
    &[real("a", |_| 1.0, &["m"]), real("b", |_| 2.0, &[]).max(3.0)],
];

struct Guid<const K: usize>;

declaration_only!(Guid, "guid", GUID_TABLES[K]);

/// The GUID is a function of the declaration: an inserted parameter (the
/// stale-description case that shifts value references), another start
/// value, unit or range each give another GUID; the same declaration always
/// the same one.
#[test]
fn guid_follows_the_declaration() {
    let guids = [
        fmi_layer::guid::<Guid<0>>(),
        fmi_layer::guid::<Guid<1>>(),
        fmi_layer::guid::<Guid<2>>(),
        fmi_layer::guid::<Guid<3>>(),
        fmi_layer::guid::<Guid<4>>(),
    ];
    for (i, a) in guids.iter().enumerate() {
        assert_eq!(a.len(), 38, "{a}");
        for b in &guids[i + 1..] {
            assert_ne!(a, b);
        }
    }
    assert_eq!(guids[0], fmi_layer::guid::<Guid<0>>());
    let xml = model_description::<Lag>(FmiVersion::Fmi3, None);
    assert!(xml.contains(&format!("instantiationToken=\"{}\"", fmi_layer::guid::<Lag>())));
}
