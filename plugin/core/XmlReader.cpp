#include "core/XmlReader.h"

#include "core/Diagnostics.h"

#include <pugixml.hpp>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace soro {
namespace {

namespace fs = std::filesystem;

// Maps byte offsets of one file to 1-based line and column.
class LineIndex {
public:
    explicit LineIndex(const std::string& text) {
        lineStarts_.push_back(0);
        for (size_t i = 0; i < text.size(); ++i)
            if (text[i] == '\n') lineStarts_.push_back(i + 1);
    }
    SourceLocation locate(const std::string& file, size_t offset) const {
        auto it = std::upper_bound(lineStarts_.begin(), lineStarts_.end(), offset);
        size_t line = static_cast<size_t>(it - lineStarts_.begin());
        return {file, static_cast<int>(line), static_cast<int>(offset - lineStarts_[line - 1] + 1)};
    }

private:
    std::vector<size_t> lineStarts_;
};

struct Reader {
    std::vector<std::string> includeStack;  // canonical paths, outermost first

    ElementDesc readFile(const std::string& path, const SourceLocation& includedFrom) {
        const SourceLocation where = includedFrom.file.empty() ? SourceLocation{path, 0, 0} : includedFrom;
        std::error_code ec;
        const fs::file_status status = fs::status(path, ec);
        if (!fs::exists(status)) throw SceneError(where, "file not found: '" + path + "'");
        // A directory or a device (/dev/zero) is never a scene: refuse it before reading.
        if (fs::is_directory(status)) throw SceneError(where, "'" + path + "' is a directory, not a scene file");
        if (!fs::is_regular_file(status)) throw SceneError(where, "'" + path + "' is not a regular file");
        std::ifstream in(path, std::ios::binary);
        if (!in) throw SceneError(where, "cannot read file '" + path + "'");
        std::stringstream buffer;
        buffer << in.rdbuf();
        return readText(buffer.str(), path);
    }

    ElementDesc readText(const std::string& text, const std::string& path) {
        std::error_code ec;
        std::string canonical = fs::weakly_canonical(path, ec).string();
        if (canonical.empty()) canonical = path;
        includeStack.push_back(canonical);
        LineIndex lines(text);

        pugi::xml_document doc;
        pugi::xml_parse_result parsed = doc.load_buffer(text.data(), text.size(), pugi::parse_default, pugi::encoding_utf8);
        if (!parsed)
            throw SceneError(lines.locate(path, static_cast<size_t>(parsed.offset)),
                             std::string("malformed XML: ") + parsed.description());
        pugi::xml_node root = doc.document_element();
        if (!root) throw SceneError(SourceLocation{path, 1, 1}, "the file contains no XML element");
        ElementDesc result = convert(root, text, lines, path);
        includeStack.pop_back();
        return result;
    }

    // Offset of the '<' opening an element: pugixml reports the offset of the element name.
    static size_t openingBracket(const pugi::xml_node& node, const std::string& text) {
        auto offset = static_cast<size_t>(node.offset_debug());
        if (offset > 0 && offset <= text.size() && text[offset - 1] == '<') return offset - 1;
        return offset;
    }

    // Scans the start tag to find where each attribute name begins (pugixml keeps no offsets
    // for attributes). The tag is well formed here, since pugixml accepted the document.
    static std::vector<size_t> attributeOffsets(size_t tagStart, const std::string& text) {
        std::vector<size_t> offsets;
        size_t i = tagStart + 1;
        auto isNameChar = [&](size_t k) {
            unsigned char c = static_cast<unsigned char>(text[k]);
            return std::isalnum(c) || c == '_' || c == ':' || c == '-' || c == '.' || c >= 0x80;
        };
        while (i < text.size() && isNameChar(i)) ++i;  // the tag name
        while (i < text.size()) {
            while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i]))) ++i;
            if (i >= text.size() || text[i] == '/' || text[i] == '>') break;
            offsets.push_back(i);
            while (i < text.size() && text[i] != '=') ++i;
            ++i;
            while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i]))) ++i;
            if (i >= text.size()) break;
            char quote = text[i++];
            while (i < text.size() && text[i] != quote) ++i;
            ++i;
        }
        return offsets;
    }

    ElementDesc convert(const pugi::xml_node& node, const std::string& text, const LineIndex& lines, const std::string& path) {
        ElementDesc element;
        element.tag = node.name();
        size_t tagStart = openingBracket(node, text);
        element.location = lines.locate(path, tagStart);
        std::vector<size_t> offsets = attributeOffsets(tagStart, text);
        size_t k = 0;
        for (pugi::xml_attribute a = node.first_attribute(); a; a = a.next_attribute(), ++k) {
            SourceLocation where = k < offsets.size() ? lines.locate(path, offsets[k]) : element.location;
            for (const auto& existing : element.attributes)
                if (existing.name == a.name())
                    throw SceneError(where, element.tag + ": attribute '" + a.name() + "' given twice");
            element.attributes.push_back({a.name(), a.value(), where});
        }
        for (pugi::xml_node child = node.first_child(); child; child = child.next_sibling()) {
            if (child.type() == pugi::node_pcdata || child.type() == pugi::node_cdata) {
                std::string value = child.value();
                size_t firstWord = 0;
                while (firstWord < value.size() && std::isspace(static_cast<unsigned char>(value[firstWord]))) ++firstWord;
                if (firstWord < value.size())
                    throw SceneError(lines.locate(path, static_cast<size_t>(child.offset_debug()) + firstWord),
                                     element.tag + ": unexpected text inside the element (values go in attributes)");
                continue;
            }
            if (child.type() != pugi::node_element) continue;  // comments, processing instructions
            ElementDesc converted = convert(child, text, lines, path);
            if (converted.tag == "Include") {
                expandInclude(converted, path, element.children);
            } else {
                element.children.push_back(std::move(converted));
            }
        }
        return element;
    }

    void expandInclude(const ElementDesc& include, const std::string& includingPath, std::vector<ElementDesc>& into) {
        const AttributeDesc* file = include.findAttribute("file");
        if (!file) throw SceneError(include.location, "Include: missing required attribute 'file'");
        for (const auto& a : include.attributes)
            if (a.name != "file")
                throw SceneError(a.location, "Include: unknown attribute '" + a.name + "'" + didYouMean(a.name, {"file"}));
        fs::path target = file->value;
        if (target.is_relative()) target = fs::path(includingPath).parent_path() / target;
        std::error_code ec;
        std::string canonical = fs::weakly_canonical(target, ec).string();
        if (std::find(includeStack.begin(), includeStack.end(), canonical) != includeStack.end()) {
            std::string chain;
            for (const auto& p : includeStack) chain += fs::path(p).filename().string() + " -> ";
            throw SceneError(file->location, "Include: cyclic include: " + chain + fs::path(canonical).filename().string());
        }
        ElementDesc included = readFile(target.string(), file->location);
        if (included.tag == "Group") {
            if (!included.attributes.empty())
                throw SceneError(included.attributes.front().location, "Group: takes no attributes");
            for (auto& child : included.children) into.push_back(std::move(child));
        } else {
            into.push_back(std::move(included));
        }
    }
};

}  // namespace

ElementDesc readSceneFile(const std::string& path) {
    Reader reader;
    return reader.readFile(path, SourceLocation{});
}

ElementDesc readSceneText(const std::string& text, const std::string& virtualPath) {
    Reader reader;
    return reader.readText(text, virtualPath);
}

}  // namespace soro
