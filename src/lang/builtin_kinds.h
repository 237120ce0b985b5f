// One-letter names for the kinds in builtin signatures, so a registry entry reads like
// its signature: {p("f", SF), p("step", F)} -> VF. Only the builtins_*.cpp files use them.
#pragma once

#include "lang/types.h"

namespace felt::lang::kinds {

constexpr Kind I = Kind::Int, F = Kind::Float, B = Kind::Bool, S = Kind::String, V = Kind::Vector, M = Kind::Matrix,
               SF = Kind::ScalarField, VF = Kind::VectorField, MF = Kind::MatrixField, D = Kind::Domain,
               SC = Kind::ScalarCache, VC = Kind::VectorCache, SH = Kind::Shape, P = Kind::Particles, C = Kind::Camera,
               L = Kind::Light, VOID = Kind::Void;

}  // namespace felt::lang::kinds
