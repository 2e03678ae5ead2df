#include "constraint/BarycentricMapping.h"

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
                                                                 output_->rest_position.get(), maxDistance.get());
    } catch (const fem::EmbeddingError& e) {
        fail(maxDistance, output_->describe() + ": " + e.what());
    } catch (const std::invalid_argument& e) {
        fail(e.what());
    }
}

}  // namespace soro
