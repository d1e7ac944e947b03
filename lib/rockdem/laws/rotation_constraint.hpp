// rotation_constraint.hpp: whether an element's rotation is held (MODEL.md, "constrained
// rotation"; Sec. 2: "Provided that elements are connected to each other, no rotation occurs";
// Sec. 4: "After breaking connections, the elements are allowed to rotate freely").
//
// A held element does not rotate: its angular velocity is zero and phi(t + dt) = phi(t), so
// the moments of its pairs and walls (eq. 19) are reactions of the constraint and do no work.
// The rule needs only the element's counts of intact and broken t = 0 bonds, which follow
// from the pair states.
#pragma once
#include "rockdem/model/case_config.hpp"

namespace rockdem {

inline bool rotation_held(RotationConstraint c, int intact_bonds, int broken_bonds) {
  switch (c) {
    case RotationConstraint::none: return false;
    case RotationConstraint::held_while_bonded: return intact_bonds > 0;
    case RotationConstraint::held_until_first_break: return intact_bonds > 0 && broken_bonds == 0;
    case RotationConstraint::bond_moment: return false;  // the bonds resist it instead
  }
  return false;
}

}  // namespace rockdem
