//! The one error type of the crate: every message names the file (when known), the object(s)
//! and the reason.

use std::path::Path;

/// Why a file could not be read, parsed or turned into a valid instance or plan.
///
/// `file` is `None` when the text did not come from a file (the `*_from_json` functions); the
/// file-level functions (`load_instance`, `read_plan_file`) fill it in.
/// The `Display` form is one line: `FILE: what: reason`.
#[derive(Debug, thiserror::Error)]
pub enum IoError {
    /// The file could not be read.
    #[error("{file}: cannot read: {source}")]
    Read {
        /// The path as given.
        file: String,
        /// The operating system's reason.
        source: std::io::Error,
    },
    /// The text is not well-formed JSON (also: a number too large for an f64, nesting deeper
    /// than 128 levels).
    #[error("{}malformed JSON at line {line}, column {column}: {msg}", at(.file))]
    Json {
        /// File, when known.
        file: Option<String>,
        /// 1-based line of the problem.
        line: usize,
        /// 1-based column of the problem.
        column: usize,
        /// The parser's reason.
        msg: String,
    },
    /// Well-formed JSON that does not follow the format: missing field, wrong type, unknown
    /// shape kind, wrong `format` tag, inconsistent start/goal files... `msg` names the object
    /// (index and id when known) and the field.
    #[error("{}{msg}", at(.file))]
    Format {
        /// File, when known.
        file: Option<String>,
        /// What is wrong, where.
        msg: String,
    },
    /// The file is well-formed but the instance is not a valid TORO instance (overlap,
    /// footprint outside the workspace, bad shape, duplicate id...).
    #[error("{}invalid instance: {source}", at(.file))]
    Instance {
        /// File, when known.
        file: Option<String>,
        /// The model's reason, naming the object(s).
        source: trlb::InstanceError,
    },
    /// A plan action names an object id the instance does not have.
    #[error("{}action {action}: unknown object id {id}", at(.file))]
    UnknownObject {
        /// File, when known.
        file: Option<String>,
        /// 0-based index of the action in `actions`.
        action: usize,
        /// The id given.
        id: u64,
    },
    /// A plan action's pose is not three finite numbers.
    #[error("{}action {action}: `to` must be [x, y, theta] of finite numbers: {msg}", at(.file))]
    NonFinite {
        /// File, when known.
        file: Option<String>,
        /// 0-based index of the action in `actions`.
        action: usize,
        /// What was found instead.
        msg: String,
    },
    /// A heteTORO named shape could not be resolved or is malformed.
    #[error("{}object {object}: shape \"{shape}\": {msg}", at(.file))]
    Shapes {
        /// Instance file, when known.
        file: Option<String>,
        /// 0-based index (= id) of the object that uses the shape.
        object: usize,
        /// The shape name (`Object_Shape`).
        shape: String,
        /// Why it could not be used (names the shape file when it was looked up).
        msg: String,
    },
}

fn at(file: &Option<String>) -> String {
    match file {
        Some(f) => format!("{f}: "),
        None => String::new(),
    }
}

impl IoError {
    /// The file the error is about, when known.
    pub fn file(&self) -> Option<&str> {
        match self {
            IoError::Read { file, .. } => Some(file),
            IoError::Json { file, .. }
            | IoError::Format { file, .. }
            | IoError::Instance { file, .. }
            | IoError::UnknownObject { file, .. }
            | IoError::NonFinite { file, .. }
            | IoError::Shapes { file, .. } => file.as_deref(),
        }
    }

    /// Sets the file to `file` unless one is already recorded.
    pub fn in_file(mut self, file: &str) -> Self {
        match &mut self {
            IoError::Read { .. } => {}
            IoError::Json { file: f, .. }
            | IoError::Format { file: f, .. }
            | IoError::Instance { file: f, .. }
            | IoError::UnknownObject { file: f, .. }
            | IoError::NonFinite { file: f, .. }
            | IoError::Shapes { file: f, .. } => {
                if f.is_none() {
                    *f = Some(file.to_string());
                }
            }
        }
        self
    }

    /// [`IoError::in_file`] with a path.
    pub fn in_path(self, path: &Path) -> Self {
        self.in_file(&path.display().to_string())
    }

    /// A format error without a file.
    pub(crate) fn format(msg: impl Into<String>) -> Self {
        IoError::Format {
            file: None,
            msg: msg.into(),
        }
    }

    /// The model's error without a file.
    pub(crate) fn instance(source: trlb::InstanceError) -> Self {
        IoError::Instance { file: None, source }
    }
}

impl From<serde_json::Error> for IoError {
    fn from(e: serde_json::Error) -> Self {
        let (line, column) = (e.line(), e.column());
        let full = e.to_string();
        let suffix = format!(" at line {line} column {column}");
        let msg = full.strip_suffix(&suffix).unwrap_or(&full).to_string();
        IoError::Json {
            file: None,
            line,
            column,
            msg,
        }
    }
}
