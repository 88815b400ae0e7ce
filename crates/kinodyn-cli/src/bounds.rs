//! The resource bounds every command shares: global flags, each with its default.
//!
//! `--max-file-bytes` bounds how much of a model file is read (a longer file, or an
//! endless device such as `/dev/zero`, is bad input: exit 2); `--max-data-bytes`
//! bounds a data file likewise (`simulate --u-table`, `--segments`, `plot`'s CSV).
//! `--max-terms`, `--max-degree` and `--max-products` are the size limits of the
//! normal form ([`kinodyn_sym::limits`]): an expression or a derivation that would
//! go over one is bad input too (exit 2), reported with the expression that hit it
//! and the flag that raises the limit ([`size_limit`], [`limit_flag`]).
//! The values are set once, by `main`, before any command runs.

use clap::Args;
use kinodyn_sym::limits::LimitKind;
use std::sync::OnceLock;

/// The global bound flags.
#[derive(Debug, Clone, Args)]
pub struct BoundArgs {
    /// Refuse a model file longer than BYTES (it is read no further).
    #[arg(
        long,
        global = true,
        value_name = "BYTES",
        default_value_t = kinodyn::model::DEFAULT_MAX_FILE_BYTES
    )]
    pub max_file_bytes: u64,
    /// Refuse a data file (`--u-table`, `--segments`, `plot`'s CSV) longer than
    /// BYTES (it is read no further).
    #[arg(
        long,
        global = true,
        value_name = "BYTES",
        default_value_t = crate::files::DEFAULT_MAX_DATA_BYTES
    )]
    pub max_data_bytes: u64,
    /// Refuse a normal form with more than N terms in one polynomial.
    #[arg(
        long,
        global = true,
        value_name = "N",
        default_value_t = kinodyn_sym::Limits::DEFAULT.max_terms
    )]
    pub max_terms: usize,
    /// Refuse to expand a product or power of total degree above N.
    #[arg(
        long,
        global = true,
        value_name = "N",
        default_value_t = kinodyn_sym::Limits::DEFAULT.max_degree
    )]
    pub max_degree: u32,
    /// Refuse a multiplication of polynomials taking more than N term products.
    #[arg(
        long,
        global = true,
        value_name = "N",
        default_value_t = kinodyn_sym::Limits::DEFAULT.max_products
    )]
    pub max_products: u64,
}

static BOUNDS: OnceLock<BoundArgs> = OnceLock::new();

/// Makes `b` the bounds of this run (the first call wins), the normal form's limits
/// included.
pub fn set(b: BoundArgs) {
    kinodyn_sym::limits::set_default_limits(kinodyn_sym::Limits {
        max_terms: b.max_terms,
        max_degree: b.max_degree,
        max_products: b.max_products,
    });
    let _ = BOUNDS.set(b);
}

/// The normal form's size limit `err` reports, however it was wrapped: a
/// [`kinodyn_sym::SizeLimit`] anywhere in its chain, or inside the library's errors
/// that carry one (the derivation's, the analysis's, a system's, a model file's
/// expression).
pub fn size_limit(err: &anyhow::Error) -> Option<LimitKind> {
    use kinodyn::analysis::AnalysisError;
    use kinodyn::compiled::CompiledSystemError;
    use kinodyn::derive::DeriveError;
    use kinodyn::mechanics::MechanicsError;
    let mechanics = |e: &MechanicsError| match e {
        MechanicsError::SizeLimit(l) => Some(l.kind),
        _ => None,
    };
    let derive = |e: &DeriveError| match e {
        DeriveError::Mechanics(m) => mechanics(m),
        _ => None,
    };
    err.chain().find_map(|e| {
        if let Some(l) = e.downcast_ref::<kinodyn_sym::SizeLimit>() {
            return Some(l.kind);
        }
        if let Some(m) = e.downcast_ref::<kinodyn::model::ModelError>() {
            return m.size_limit();
        }
        if let Some(m) = e.downcast_ref::<MechanicsError>() {
            return mechanics(m);
        }
        if let Some(d) = e.downcast_ref::<DeriveError>() {
            return derive(d);
        }
        match e.downcast_ref::<AnalysisError>() {
            Some(AnalysisError::SizeLimit(l)) => return Some(l.kind),
            Some(_) => return None,
            None => {}
        }
        match e.downcast_ref::<CompiledSystemError>()? {
            CompiledSystemError::Mechanics(m) => mechanics(m),
            CompiledSystemError::Derive(d) => derive(d),
            _ => None,
        }
    })
}

/// The flag that raises the size limit `kind` ([`BoundArgs`]).
pub fn limit_flag(kind: LimitKind) -> &'static str {
    match kind {
        LimitKind::Terms => "--max-terms",
        LimitKind::Degree => "--max-degree",
        LimitKind::Products | LimitKind::Coefficients => "--max-products",
    }
}

/// The longest model file read, in bytes.
pub fn max_file_bytes() -> u64 {
    BOUNDS
        .get()
        .map_or(kinodyn::model::DEFAULT_MAX_FILE_BYTES, |b| b.max_file_bytes)
}

/// The longest data file read, in bytes.
pub fn max_data_bytes() -> u64 {
    BOUNDS
        .get()
        .map_or(crate::files::DEFAULT_MAX_DATA_BYTES, |b| b.max_data_bytes)
}
