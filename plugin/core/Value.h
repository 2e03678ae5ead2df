#pragma once
#include "core/Component.h"

namespace soro {

// <Value name="initialTension" value="580"/>: one number, named once, that other attributes of
// the scene take by data link (initialForce="@initialTension.value"), so that a scene made of
// included parts can set a quantity that several parts share. It has no unit of its own: the
// attributes linking to it give theirs (docs/scene-format.md).
class Value : public Component {
public:
    Attr<double> value{this, "value", 0.0, "", "The number; attributes of the same kind take it by data link @name.value",
                       Check().required()};
};

}  // namespace soro
