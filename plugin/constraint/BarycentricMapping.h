#pragma once
// Embeds a child point set (cable attachment and via points, effector points, visual vertices)
// in the tetrahedra of the parent soft body, as SOFA's BarycentricMapping: each child point
// follows p = sum_a w_a x_a over the 4 nodes of its tetrahedron (weights fixed at rest). A point
// outside the mesh extrapolates from the tetrahedron with the nearest centroid, as SOFA does
// (outsideRule="centroid"), or from the tetrahedron nearest as a solid (outsideRule="nearest": the
// shortest extrapolation, soro's rule before it followed SOFA's); farther than maxDistance from the
// mesh it is an error naming the point and its distance. Positions map down (parent -> child) at
// every sample, before controllers and outputs; constraint rows map up: H_parent = H_child J with
// J = d p / d x.
//
// Placement (SOFA's idiom): in a child node of the soft body, next to the MechanicalObject that
// holds the points: input = the parent node's MechanicalObject, output = this node's.
#include "core/Component.h"
#include "fem/BarycentricEmbedding.h"
#include "softbody/MechanicalObject.h"

#include <memory>

namespace soro {

class BarycentricMapping : public Component {
public:
    Link<MechanicalObject> input{this, "input", "MechanicalObject", "The soft body (default: the parent node's MechanicalObject)"};
    Link<MechanicalObject> output{this, "output", "MechanicalObject", "The mapped points (default: this node's MechanicalObject)"};
    Attr<double> maxDistance{this, "maxDistance", 5.0, "mm", "Largest distance of a point outside the mesh from its nearest tetrahedron",
                             Check().nonNegative()};
    Attr<std::string> outsideRule{this, "outsideRule", "centroid", "",
                                  "A point outside every tetrahedron is bound to the one whose centroid is nearest (centroid: "
                                  "SOFA's rule) or to the one nearest as a solid (nearest: the shortest extrapolation)",
                                  Check().oneOf({"centroid", "nearest"})};

    void init(Scene& scene) override;
    // At every sample (Phase::Map, after the solvers): the output's positions and velocities
    // mapped from the input's.
    std::unique_ptr<SampleTask> makeSampleTask(const RunContext& context) const override;
    const MechanicalObject& getInput() const { return *input_; }
    const MechanicalObject& getOutput() const { return *output_; }
    const fem::BarycentricEmbedding& getEmbedding() const { return *embedding_; }

private:
    MechanicalObject* input_ = nullptr;
    MechanicalObject* output_ = nullptr;
    std::unique_ptr<fem::BarycentricEmbedding> embedding_;
};

}  // namespace soro
