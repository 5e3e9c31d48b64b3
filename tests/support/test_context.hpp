#pragma once
// The in-memory test context now ships with the SDK as <tribosim/testing.hpp>; this name is kept
// only for tests that still include it.
#include "tribosim/testing.hpp"
