//! The resource bounds every command shares: global flags, each with its default.
//!
//! `--max-file-bytes` bounds how much of a model file is read (a longer file, or an
//! endless device such as `/dev/zero`, is bad input: exit 2); `--max-data-bytes`
//! bounds a data file likewise (`simulate --u-table`, `--segments`, `plot`'s CSV).
//! `--max-terms`, `--max-degree` and `--max-products` are the size limits of the
//! normal form ([`kinodyn_sym::limits`]): an expression or a derivation that would
//! go over one is bad input too (exit 2), reported with the expression that hit it.
//! The values are set once, by `main`, before any command runs.

use clap::Args;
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

/// Whether `err` is a size limit of the normal form, however it was wrapped.
pub fn is_size_limit(err: &anyhow::Error) -> bool {
    err.chain().any(|e| {
        e.is::<kinodyn_sym::SizeLimit>()
            || matches!(
                e.downcast_ref::<kinodyn::mechanics::MechanicsError>(),
                Some(kinodyn::mechanics::MechanicsError::SizeLimit(_))
            )
            || matches!(
                e.downcast_ref::<kinodyn::analysis::AnalysisError>(),
                Some(kinodyn::analysis::AnalysisError::SizeLimit(_))
            )
            || matches!(
                e.downcast_ref::<kinodyn::derive::DeriveError>(),
                Some(kinodyn::derive::DeriveError::Mechanics(
                    kinodyn::mechanics::MechanicsError::SizeLimit(_)
                ))
            )
    })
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
