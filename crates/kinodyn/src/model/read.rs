//! Reading a model: from its text, a built-in name or a file read within a bound;
//! then a variant merged in, or parameter values overridden (each checked as the file
//! is: [`super::load`], [`super::zero_denominator`]).

use super::error::{ErrorKind, ModelError};
use super::{Model, builtin, load, zero_denominator};
use crate::urdf::{UrdfError, UrdfOptions, model_file, read_urdf};
use std::io::Read;
use std::sync::Arc;

/// The longest model file [`Model::load`] reads, in bytes (4 MiB; the built-in models
/// are a few kilobytes). [`Model::load_bounded`] takes another bound.
pub const DEFAULT_MAX_FILE_BYTES: u64 = 4 << 20;

/// Why a file could not be read as text within its bound.
enum ReadError {
    Io(std::io::Error),
    TooLarge,
    NotText(usize),
}

/// The text of the file at `path`, read through a reader that stops after
/// `max_bytes + 1` bytes, so that neither a large file nor an endless device
/// (`/dev/zero`) is read to the end.
fn read_bounded(path: &str, max_bytes: u64) -> Result<String, ReadError> {
    let file = std::fs::File::open(path).map_err(ReadError::Io)?;
    let meta = file.metadata().map_err(ReadError::Io)?;
    if meta.is_dir() {
        return Err(ReadError::Io(std::io::Error::other("it is a directory")));
    }
    if meta.is_file() && meta.len() > max_bytes {
        return Err(ReadError::TooLarge);
    }
    let mut bytes = Vec::new();
    file.take(max_bytes.saturating_add(1))
        .read_to_end(&mut bytes)
        .map_err(ReadError::Io)?;
    if bytes.len() as u64 > max_bytes {
        return Err(ReadError::TooLarge);
    }
    String::from_utf8(bytes).map_err(|e| ReadError::NotText(e.utf8_error().valid_up_to()))
}

impl Model {
    /// Parses and validates model-file text; `origin` names it in error messages.
    ///
    /// Fails with a [`ModelError`] naming line and column on any mistake; never panics.
    #[allow(clippy::should_implement_trait)]
    pub fn from_str(text: &str, origin: &str) -> Result<Model, ModelError> {
        load::build(Arc::from(text), origin, None)
    }

    /// Loads a built-in model by name (see [`builtin::list`]), or else the file at
    /// `path_or_name`, read up to [`DEFAULT_MAX_FILE_BYTES`]. A built-in name wins over
    /// a file of the same name; write `./unicycle` for the file.
    pub fn load(path_or_name: &str) -> Result<Model, ModelError> {
        Model::load_bounded(path_or_name, DEFAULT_MAX_FILE_BYTES)
    }

    /// [`Model::load`], reading at most `max_bytes` of a model file: a longer file (or
    /// an endless one, such as a device) is refused with [`ErrorKind::TooLarge`]
    /// after reading `max_bytes + 1` bytes, never read to the end. A directory is
    /// refused with [`ErrorKind::Io`].
    pub fn load_bounded(path_or_name: &str, max_bytes: u64) -> Result<Model, ModelError> {
        if let Some(b) = builtin::get(path_or_name) {
            return Model::from_str(b.text, &format!("{}.toml", b.name));
        }
        let fail = |kind: ErrorKind, message: String| {
            ModelError::at(kind, path_or_name, &Arc::from(""), None, message)
        };
        let text = read_bounded(path_or_name, max_bytes).map_err(|e| match e {
            ReadError::Io(e) => fail(
                ErrorKind::Io,
                format!(
                    "cannot read the model file ({e}), and it is not a built-in model ({})",
                    builtin::list()
                        .iter()
                        .map(|(n, _)| *n)
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            ),
            ReadError::TooLarge => fail(
                ErrorKind::TooLarge,
                format!(
                    "the model file is longer than {max_bytes} bytes, the limit of a model file"
                ),
            ),
            ReadError::NotText(at) => fail(
                ErrorKind::Io,
                format!("the model file is not UTF-8 text (invalid byte at offset {at})"),
            ),
        })?;
        if path_or_name.to_ascii_lowercase().ends_with(".urdf") {
            return Model::from_urdf(&text, path_or_name, &UrdfOptions::default());
        }
        Model::from_str(&text, path_or_name)
    }

    /// The robot of the URDF `text` (named `origin`) as a model with spatial bodies:
    /// the model file [`crate::urdf::model_file`] writes (its `source` the file name
    /// of `origin`), loaded. A URDF mistake is
    /// reported at its line and column in the URDF text.
    pub fn from_urdf(text: &str, origin: &str, options: &UrdfOptions) -> Result<Model, ModelError> {
        let robot = read_urdf(text, options).map_err(|e| urdf_error(text, origin, &e))?;
        let file_name = origin.rsplit(['/', '\\']).next().unwrap_or(origin);
        let file = model_file(&robot, file_name);
        Model::from_str(&file, origin)
    }

    /// The model with the variant `[variants.NAME]` merged in, key by key; parameter
    /// overrides already applied are kept.
    pub fn with_variant(&self, name: &str) -> Result<Model, ModelError> {
        let m = load::build(self.text.clone(), &self.origin, Some(name))?;
        let overrides: Vec<(&str, f64)> = self
            .overrides
            .iter()
            .map(|(n, v)| (n.as_str(), *v))
            .collect();
        m.with_params(&overrides)
    }

    /// The model with parameter values overridden. Fails on a name that is not a
    /// parameter, a value that is not finite, or values that make a denominator of
    /// the model's expressions 0 (`tan(phi)/l` with l = 0, [`ErrorKind::Value`]).
    pub fn with_params(&self, values: &[(&str, f64)]) -> Result<Model, ModelError> {
        let mut m = self.clone();
        for &(name, value) in values {
            let Some(p) = m.parameters.iter_mut().find(|p| p.name == name) else {
                let known: Vec<&str> = self.parameters.iter().map(|p| p.name.as_str()).collect();
                return Err(self.flag_error(
                    ErrorKind::UnknownParameter,
                    format!(
                        "unknown parameter `{name}`; the parameters are: {}",
                        list_or_none(&known)
                    ),
                ));
            };
            if !value.is_finite() {
                return Err(self.flag_error(
                    ErrorKind::Value,
                    format!("parameter `{name}` = {value} is not finite"),
                ));
            }
            p.value = value;
            m.overrides.retain(|(n, _)| n != name);
            m.overrides.push((name.to_string(), value));
        }
        zero_denominator::check(&m)?;
        Ok(m)
    }
}

/// A URDF error as a model error, placed at its line and column of `text`.
fn urdf_error(text: &str, origin: &str, e: &UrdfError) -> ModelError {
    let line_start: usize = text
        .split_inclusive('\n')
        .take(e.line.saturating_sub(1) as usize)
        .map(str::len)
        .sum();
    let offset = text[line_start.min(text.len())..]
        .char_indices()
        .nth(e.column.saturating_sub(1) as usize)
        .map_or(text.len(), |(i, _)| line_start + i);
    let end = text[offset..]
        .chars()
        .next()
        .map_or(offset, |c| offset + c.len_utf8());
    ModelError::at(
        ErrorKind::Urdf,
        origin,
        &Arc::from(text),
        Some(offset..end),
        e.message.clone(),
    )
}

fn list_or_none(names: &[&str]) -> String {
    if names.is_empty() {
        "(none)".to_string()
    } else {
        names.join(", ")
    }
}
