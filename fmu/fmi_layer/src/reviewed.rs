//! The reviewed copies of what a model declares, kept in the repository
//! (`modeldescription/`): its model descriptions and its parameters' paper
//! symbols, each checked against what the declaration gives now.

use crate::description::{model_description, FmiVersion};
use crate::model::Model;

/// The reviewed copies `<dir>/<id>.xml` (FMI 2.0) and `<dir>/fmi3/<id>.xml`
/// (FMI 3.0) of `M`'s model descriptions, without generation date: `Ok` if
/// both equal what the declaration gives. With `UPDATE_MODEL_DESCRIPTION=1`
/// in the environment they are rewritten first.
pub fn check_reviewed_copies<M: Model>(dir: &std::path::Path) -> Result<(), String> {
    let copies = [(FmiVersion::Fmi2, ""), (FmiVersion::Fmi3, "fmi3")].map(|(version, sub)| {
        (dir.join(sub).join(format!("{}.xml", M::MODEL_IDENTIFIER)), model_description::<M>(version, None))
    });
    check_reviewed(&copies)
}

/// `Ok` if each file `path` holds its `text`; with `UPDATE_MODEL_DESCRIPTION=1`
/// in the environment the files are rewritten first. The error names the
/// stale files.
pub(crate) fn check_reviewed(copies: &[(std::path::PathBuf, String)]) -> Result<(), String> {
    let update = std::env::var_os("UPDATE_MODEL_DESCRIPTION").is_some_and(|v| v == "1");
    let mut stale = Vec::new();
    for (path, text) in copies {
        if update {
            std::fs::create_dir_all(path.parent().expect("a file has a parent"))
                .and_then(|()| std::fs::write(path, text))
                .map_err(|e| format!("{}: {e}", path.display()))?;
        }
        if std::fs::read_to_string(path).ok().as_deref() != Some(text.as_str()) {
            stale.push(path.display().to_string());
        }
    }
    match stale.is_empty() {
        true => Ok(()),
        false => Err(format!(
            "stale: {}; rewrite with `UPDATE_MODEL_DESCRIPTION=1 cargo test` of the model crate",
            stale.join(", ")
        )),
    }
}
