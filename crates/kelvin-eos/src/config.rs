//! `[eos]`: the equation of state of a run, declared once (key, one line of meaning, unit,
//! default; docs/config.md has the sources).

use crate::{EosId, Metals};
use std::path::PathBuf;

kelvin_api::config_section! {
    /// `[eos]`: equation of state.
    #[section = "eos"]
    pub struct EosConfig {
        /// equation of state: scvh95 (Saumon, Chabrier & van Horn 1995) or cms19
        #[unit = "-"]
        pub id: EosId = EosId::Scvh95,
        /// helium mass fraction Y of the envelope (CR16 §2: 0.25)
        #[unit = "1"]
        pub y: f64 = 0.25,
        /// metal mass fraction Z of the envelope (CR16 §2: 0.03)
        #[unit = "1"]
        pub z: f64 = 0.03,
        /// how metals enter the SCvH EOS: as_helium (MESA r7623) or additive_volume
        #[unit = "-"]
        pub metals: Metals = Metals::AsHelium,
        /// directory with the optional large tables (CMS19); default: $KELVIN_DATA
        #[unit = "path"]
        #[serde(skip_serializing_if = "Option::is_none")]
        pub data_dir: Option<PathBuf> = None,
        /// evaluate the EOS from a table pre-mixed for this composition (speed)
        #[unit = "bool"]
        pub premixed: bool = true,
    }
}
