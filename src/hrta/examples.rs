//! The example workplaces of `examples/workplaces/`, embedded in the library so that
//! benchmarks, doc tests and `cognicell bench hrta` work without the repository at hand.

use super::error::HrtaError;
use super::load::parse_with;
use super::workplace::Workplace;
use std::path::Path;

/// `(file name, text)` of every embedded example file.
pub const FILES: [(&str, &str); 4] = [
    (
        "golf7.toml",
        include_str!("../../examples/workplaces/golf7.toml"),
    ),
    (
        "golf7-6tasks.toml",
        include_str!("../../examples/workplaces/golf7-6tasks.toml"),
    ),
    (
        "golf7-cell.toml",
        include_str!("../../examples/workplaces/golf7-cell.toml"),
    ),
    (
        "golf7-12tasks.toml",
        include_str!("../../examples/workplaces/golf7-12tasks.toml"),
    ),
];

fn text_of(name: &str) -> Option<&'static str> {
    FILES.iter().find(|(n, _)| *n == name).map(|(_, t)| *t)
}

/// Load an embedded example by file name (`"golf7.toml"`, `"golf7-6tasks.toml"`).
pub fn example(name: &str) -> Result<Workplace, HrtaError> {
    let text =
        text_of(name).ok_or_else(|| HrtaError::Usage(format!("no embedded example `{name}`")))?;
    let path = Path::new("examples/workplaces").join(name);
    parse_with(text, &path, &|p: &Path| {
        let file = p.file_name().and_then(|f| f.to_str()).unwrap_or("");
        text_of(file)
            .map(str::to_string)
            .ok_or_else(|| std::io::Error::new(std::io::ErrorKind::NotFound, "not embedded"))
    })
}
