#pragma once
// Reads an XML scene file into a SceneDescription, keeping file:line:col for every element and
// attribute. `<Include file="..."/>` is expanded here: the included file's root element replaces
// the Include (a root named `Group` contributes its children instead); relative paths are relative
// to the including file; errors inside an included file name that file; cycles are errors.
#include "core/SceneDescription.h"

namespace soro {

// Throws SceneError for unreadable files, malformed XML, bad or cyclic includes.
ElementDesc readSceneFile(const std::string& path);
// Same, from text in memory (`virtualPath` is used in messages and to resolve includes).
ElementDesc readSceneText(const std::string& text, const std::string& virtualPath);

}  // namespace soro
