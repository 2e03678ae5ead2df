#include "constraint/BarycentricMapping.h"

#include "core/Sample.h"
#include "core/Scene.h"
#include "softbody/MechanicalObject.h"
#include "softbody/MeshTopology.h"

namespace soro {

void BarycentricMapping::init(Scene& scene) {
    // Output: the points of this node; input: the body of the parent node, unless linked.
    output_ = output.get() ? output.get() : &findNodeMechanicalObject(*this, scene);
    if (input.get()) {
        input_ = input.get();
    } else {
        const Node* parent = getNode()->getParent();
        if (!parent) fail("has no parent node: give input=\"@path/to/body\"");
        for (const auto& c : parent->getComponents())
            if (auto* mo = dynamic_cast<MechanicalObject*>(c.get())) {
                if (input_) fail("the parent node holds several MechanicalObjects: give input=\"@...\"");
                input_ = mo;
            }
        if (!input_) fail("the parent node " + parent->getPath() + " has no MechanicalObject: give input=\"@...\"");
    }
    if (input_ == output_) fail(input, "input and output are the same MechanicalObject");
    scene.requireInitialized(*input_);
    scene.requireInitialized(*output_);

    // The parent's tetrahedra: the mesh of the input's node.
    const MeshSource* mesh = findNodeMesh(*input_, scene);
    if (!mesh || mesh->getTetrahedra().empty())
        fail(input, input_->describe() + " has no tetrahedra in its node to embed points in");
    try {
        embedding_ = std::make_unique<fem::BarycentricEmbedding>(input_->getRestPositions(), mesh->getTetrahedra(),
                                                                 output_->rest_position.get(), maxDistance.get(),
                                                                 outsideRule.get() == "centroid"
                                                                     ? fem::BarycentricEmbedding::OutsideRule::NearestCentroid
                                                                     : fem::BarycentricEmbedding::OutsideRule::NearestTetrahedron);
    } catch (const fem::EmbeddingError& e) {
        fail(maxDistance, output_->describe() + ": " + e.what());
    } catch (const std::invalid_argument& e) {
        fail(e.what());
    }
}

namespace {

// p = J x and v_p = J v (the map is linear) at every sample, the initial one included.
class MappingTask : public SampleTask {
public:
    explicit MappingTask(const BarycentricMapping& mapping) : mapping_(mapping) {}
    Phase getPhase() const override { return Phase::Map; }
    void atSample(const SampleInfo&, SimTK::State& state) override {
        const SoftBodyState& body = mapping_.getInput().getState(state);
        SoftBodyState& points = mapping_.getOutput().updState(state);
        const fem::BarycentricEmbedding& embedding = mapping_.getEmbedding();
        for (int i = 0; i < embedding.getNumPoints(); ++i) {
            points.x.segment<3>(3 * i) = embedding.mapPoint(i, body.x);
            if (points.v.size() == points.x.size() && body.v.size() == body.x.size())
                points.v.segment<3>(3 * i) = embedding.mapPoint(i, body.v);
        }
    }

private:
    const BarycentricMapping& mapping_;
};

}  // namespace

std::unique_ptr<SampleTask> BarycentricMapping::makeSampleTask(const RunContext&) const {
    return std::make_unique<MappingTask>(*this);
}

}  // namespace soro
