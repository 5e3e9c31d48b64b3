#include "prescribed_contact.hpp"

#include "tribosim/abi.hpp"

TRIBOSIM_PLUGIN(tribosim::contact::PrescribedContact, "prescribed", "1.0.0",
                "Prescribed contact pressure (uniform rectangle, Hertz ellipse or strip, or from a file) for "
                "validating downstream models")
