#pragma once
// Umbrella header: everything a user of blastgran needs.
#include <blastgran/version.hpp>

#include <blastgran/core/error.hpp>
#include <blastgran/core/rng.hpp>
#include <blastgran/core/timer.hpp>
#include <blastgran/core/units.hpp>
#include <blastgran/core/vec.hpp>

#include <blastgran/dem/contact_law.hpp>
#include <blastgran/dem/engine.hpp>
#include <blastgran/dem/particle_set.hpp>
#include <blastgran/dem/symmetry.hpp>
#include <blastgran/dem/wall.hpp>
