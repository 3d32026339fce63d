//! One module per subcommand.

pub mod model;
pub mod muscles;
pub mod run;
