#include "polonsky_keer_contact.hpp"

#include "tribosim/abi.hpp"

TRIBOSIM_PLUGIN(tribosim::contact::PolonskyKeerContact, "polonsky_keer", "1.0.0",
                "Elastic rough-surface normal contact: Polonsky-Keer conjugate gradient with DC-FFT, hardness cap, "
                "line-contact compensation")
