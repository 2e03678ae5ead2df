#include "sweep/SweepFile.h"

#include "core/Diagnostics.h"
#include "core/ElementReader.h"
#include "core/XmlReader.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <limits>
#include <numeric>
#include <random>
#include <set>
#include <sstream>

namespace soro::sweep {

namespace fs = std::filesystem;

namespace {

// Levels written as "1 2 3" (numbers) or "a b c; d e f" (texts separated by ';').
std::vector<std::string> splitLevels(const std::string& text) {
    std::vector<std::string> out;
    auto trim = [](std::string s) {
        size_t b = s.find_first_not_of(" \t\n");
        size_t e = s.find_last_not_of(" \t\n");
        return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
    };
    if (text.find(';') != std::string::npos) {
        std::stringstream in(text);
        std::string item;
        while (std::getline(in, item, ';')) out.push_back(trim(item));
    } else {
        std::stringstream in(text);
        std::string item;
        while (in >> item) out.push_back(item);
    }
    return out;
}

Parameter readParameter(const ElementDesc& e) {
    ElementReader r(e, {"name", "path", "values", "min", "max", "count"});
    Parameter p;
    p.name = r.required("name");
    if (!std::isalpha(static_cast<unsigned char>(p.name[0])) && p.name[0] != '_')
        throw SceneError(r.where("name"), "<Parameter>: name '" + p.name + "' must start with a letter (it is a variable of the Set expressions)");
    for (char c : p.name)
        if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_')
            throw SceneError(r.where("name"), "<Parameter>: name '" + p.name + "' may hold letters, digits and '_' only");
    p.path = r.text("path");
    p.location = e.location;
    p.pathLocation = r.where("path");
    if (const AttributeDesc* v = r.find("values")) {
        p.values = splitLevels(v->value);
        if (p.values.empty() || std::any_of(p.values.begin(), p.values.end(), [](const std::string& s) { return s.empty(); }))
            throw SceneError(v->location, "<Parameter> '" + p.name + "': attribute 'values': empty level in '" + v->value + "'");
        if (r.find("min") || r.find("max") || r.find("count"))
            throw SceneError(v->location, "<Parameter> '" + p.name + "': give either 'values' or 'min', 'max' (and 'count'), not both");
        if (p.path.empty())
            for (const std::string& level : p.values)
                if (!ElementReader::parseNumber(level))
                    throw SceneError(v->location, "<Parameter> '" + p.name + "': level '" + level +
                                                      "' is not a number; a parameter without 'path' is a variable of the Set expressions");
    } else {
        p.min = r.number("min");
        p.max = r.number("max");
        if (!p.min || !p.max) throw SceneError(e.location, "<Parameter> '" + p.name + "': give 'values', or 'min' and 'max'");
        if (*p.max < *p.min)
            throw SceneError(r.where("max"), "<Parameter> '" + p.name + "': max " + formatShortest(*p.max) + " is below min " + formatShortest(*p.min));
        p.count = static_cast<int>(r.integer("count", 0, 1, kMaxVariants));
    }
    return p;
}

}  // namespace

SweepFile readSweepFile(const std::string& path) { return readSweep(readSceneFile(path), path); }

SweepFile readSweepText(const std::string& text, const std::string& virtualPath) {
    return readSweep(readSceneText(text, virtualPath), virtualPath);
}

SweepFile readSweep(const ElementDesc& root, const std::string& path) {
    SweepFile sweep;
    sweep.file = path;
    sweep.location = root.location;
    if (root.tag != "Sweep") throw SceneError(root.location, "the root element of a sweep file must be <Sweep>, got <" + root.tag + ">");
    ElementReader r(root, {"name", "scene", "solver", "generator", "count", "seed"});
    // The scene, relative to the sweep file.
    fs::path scene = r.required("scene");
    if (scene.is_relative()) scene = fs::path(path).parent_path() / scene;
    sweep.scene = scene.lexically_normal().string();
    std::error_code ec;  // a name too long for the system is "no file", not an exception
    if (!fs::exists(sweep.scene, ec)) throw SceneError(r.where("scene"), "<Sweep>: attribute 'scene': no file " + sweep.scene);
    sweep.solver = r.text("solver");
    sweep.generator = r.text("generator", "grid");
    const std::vector<std::string> generators{"grid", "list", "random", "latin"};
    if (std::find(generators.begin(), generators.end(), sweep.generator) == generators.end())
        throw SceneError(r.where("generator"), "<Sweep>: attribute 'generator': expected grid, list, random or latin, got '" + sweep.generator + "'" +
                                                   didYouMean(sweep.generator, generators));
    sweep.count = static_cast<int>(r.integer("count", 0, 1, kMaxVariants));
    if ((sweep.generator == "random" || sweep.generator == "latin") && sweep.count == 0)
        throw SceneError(root.location, "<Sweep>: generator '" + sweep.generator + "' needs 'count' (the number of variants)");
    if ((sweep.generator == "grid" || sweep.generator == "list") && r.find("count"))
        throw SceneError(r.where("count"), "<Sweep>: 'count' is for the random and latin generators; a " + sweep.generator +
                                               " sweep has as many variants as its " + (sweep.generator == "grid" ? "levels give" : "<Variant> elements"));
    sweep.seed = static_cast<std::uint64_t>(r.integer("seed", 1, 0, std::numeric_limits<long>::max()));

    std::vector<const ElementDesc*> variants;
    for (const ElementDesc& child : root.children) {
        if (child.tag == "Parameter") {
            Parameter p = readParameter(child);
            for (const Parameter& q : sweep.parameters)
                if (q.name == p.name) throw SceneError(child.location, "<Parameter>: a second parameter named '" + p.name + "' (first at " + q.location.str() + ")");
            sweep.parameters.push_back(std::move(p));
        } else if (child.tag == "Set") {
            ElementReader s(child, {"path", "value"});
            Assignment a{s.required("path"), s.required("value"), child.location, s.where("value"), s.where("path")};
            if (a.path.find('.') == std::string::npos)
                throw SceneError(s.where("path"), "<Set>: attribute 'path': expected Node/component.attribute, got '" + a.path + "'");
            sweep.assignments.push_back(std::move(a));
        } else if (child.tag == "Variant") {
            variants.push_back(&child);
        } else if (child.tag == "Workspace") {
            ElementReader w(child, {"samples", "nearSingular", "step"});
            sweep.workspace.enabled = true;
            sweep.workspace.samples = static_cast<int>(w.integer("samples", 100, 4));
            sweep.workspace.nearSingular = w.positive("nearSingular", 0.01);
            sweep.workspace.step = w.positive("step", 0.0);
        } else if (child.tag == "Accuracy") {
            ElementReader a(child, {"controller", "targets", "samples", "tolerance"});
            sweep.accuracy.enabled = true;
            sweep.accuracy.controller = a.required("controller");
            sweep.accuracy.targets = static_cast<int>(a.integer("targets", 5, 1));
            sweep.accuracy.samples = static_cast<int>(a.integer("samples", 50, 1));
            sweep.accuracy.tolerance = a.positive("tolerance", 0.1);
        } else if (child.tag == "Rank") {
            ElementReader k(child, {"metric", "order", "top"});
            sweep.rank.metric = k.required("metric");
            const std::string order = k.text("order", "max");
            if (order != "max" && order != "min")
                throw SceneError(k.where("order"), "<Rank>: attribute 'order': expected max or min, got '" + order + "'");
            sweep.rank.maximize = order == "max";
            sweep.rank.top = static_cast<int>(k.integer("top", 5, 1));
        } else {
            const std::vector<std::string> tags{"Parameter", "Set", "Variant", "Workspace", "Accuracy", "Rank"};
            throw SceneError(child.location, "<Sweep>: unknown element <" + child.tag + ">" + didYouMean(child.tag, tags) +
                                                 " (elements: " + ElementReader::join(tags) + ")");
        }
    }
    if (sweep.parameters.empty()) throw SceneError(root.location, "<Sweep>: no <Parameter>");
    if (sweep.accuracy.enabled && !sweep.workspace.enabled)
        throw SceneError(root.location, "<Sweep>: <Accuracy> needs <Workspace>: its targets are points of the nominal workspace");
    if (sweep.accuracy.enabled && sweep.accuracy.targets > sweep.workspace.samples)
        throw SceneError(root.location, "<Sweep>: <Accuracy targets=" + std::to_string(sweep.accuracy.targets) +
                                            "> exceeds the workspace samples (" + std::to_string(sweep.workspace.samples) + ")");

    // Levels each generator needs.
    for (const Parameter& p : sweep.parameters) {
        if (sweep.generator == "grid" && p.values.empty() && p.count == 0 && *p.min != *p.max)
            throw SceneError(p.location, "<Parameter> '" + p.name + "': a grid needs 'count' (levels from min to max) or 'values'");
        if (sweep.generator == "latin" && !p.values.empty())
            throw SceneError(p.location, "<Parameter> '" + p.name + "': the latin generator needs 'min' and 'max' (a range to stratify), not 'values'");
    }
    if (sweep.generator == "grid") {
        double product = 1;
        for (const Parameter& p : sweep.parameters)
            product *= p.values.empty() ? std::max(p.count, 1) : static_cast<double>(p.values.size());
        if (product > kMaxVariants)
            throw SceneError(root.location, "<Sweep>: the grid has " + formatShortest(product) + " variants (the product of the parameters' levels), more than " +
                                                std::to_string(kMaxVariants));
    }
    if (sweep.generator == "list") {
        if (variants.empty()) throw SceneError(root.location, "<Sweep generator=\"list\">: no <Variant> element");
        if (variants.size() > static_cast<size_t>(kMaxVariants))
            throw SceneError(root.location, "<Sweep generator=\"list\">: " + std::to_string(variants.size()) + " <Variant> elements, more than " +
                                                std::to_string(kMaxVariants));
        for (const ElementDesc* v : variants) {
            std::vector<std::string> names;
            for (const Parameter& p : sweep.parameters) names.push_back(p.name);
            ElementReader vr(*v, names);
            std::vector<std::string> values;
            for (const Parameter& p : sweep.parameters) {
                std::string value = vr.required(p.name);
                if (p.path.empty() && !ElementReader::parseNumber(value))
                    throw SceneError(vr.where(p.name), "<Variant>: attribute '" + p.name + "': expected a number, got '" + value + "'");
                values.push_back(value);
            }
            sweep.listed.push_back(std::move(values));
            sweep.listedLocations.push_back(v->location);
        }
    } else if (!variants.empty()) {
        throw SceneError(variants.front()->location, "<Variant> is for generator=\"list\" (this sweep's generator is " + sweep.generator + ")");
    }
    return sweep;
}

Variables getVariables(const SweepFile& sweep, const Variant& variant) {
    Variables vars;
    for (size_t i = 0; i < sweep.parameters.size(); ++i)
        if (std::optional<double> v = ElementReader::parseNumber(variant.values[i])) vars[sweep.parameters[i].name] = *v;
    return vars;
}

std::vector<Variant> makeVariants(const SweepFile& sweep) {
    const size_t n = sweep.parameters.size();
    // The parameter values of every variant.
    std::vector<std::vector<std::string>> table;
    auto levels = [](const Parameter& p) {
        if (!p.values.empty()) return p.values;
        std::vector<std::string> out;
        const int count = std::max(p.count, 1);
        for (int i = 0; i < count; ++i)
            out.push_back(formatShortest(count == 1 ? *p.min : *p.min + (*p.max - *p.min) * i / (count - 1)));
        return out;
    };
    if (sweep.generator == "grid") {
        std::vector<std::vector<std::string>> all;
        for (const Parameter& p : sweep.parameters) all.push_back(levels(p));
        std::vector<size_t> digit(n, 0);
        for (;;) {
            std::vector<std::string> row;
            for (size_t i = 0; i < n; ++i) row.push_back(all[i][digit[i]]);
            table.push_back(std::move(row));
            size_t i = n;
            while (i > 0 && ++digit[i - 1] == all[i - 1].size()) digit[--i] = 0;
            if (i == 0) break;
        }
    } else if (sweep.generator == "list") {
        table = sweep.listed;
    } else {
        // random and latin: one generator seeded by the sweep's seed.
        std::mt19937_64 random(sweep.seed);
        std::uniform_real_distribution<double> unit(0.0, 1.0);
        const int count = sweep.count;
        table.assign(count, std::vector<std::string>(n));
        for (size_t j = 0; j < n; ++j) {
            const Parameter& p = sweep.parameters[j];
            std::vector<int> strata(count);
            std::iota(strata.begin(), strata.end(), 0);
            if (sweep.generator == "latin") std::shuffle(strata.begin(), strata.end(), random);
            for (int i = 0; i < count; ++i) {
                if (!p.values.empty()) {
                    table[i][j] = p.values[std::min(p.values.size() - 1, static_cast<size_t>(unit(random) * p.values.size()))];
                } else {
                    const double u = sweep.generator == "latin" ? (strata[i] + unit(random)) / count : unit(random);
                    table[i][j] = formatShortest(*p.min + (*p.max - *p.min) * u);
                }
            }
        }
    }

    std::vector<Variant> variants;
    for (size_t k = 0; k < table.size(); ++k) {
        Variant v;
        v.index = static_cast<int>(k);
        v.values = table[k];
        const Variables vars = getVariables(sweep, v);
        for (size_t i = 0; i < n; ++i)
            if (!sweep.parameters[i].path.empty())
                v.overrides.push_back({sweep.parameters[i].path, v.values[i], sweep.parameters[i].location, sweep.parameters[i].pathLocation});
        for (const Assignment& a : sweep.assignments) {
            try {
                v.overrides.push_back({a.path, expandTemplate(a.valueTemplate, vars), a.valueLocation, a.pathLocation});
            } catch (const ExpressionError& e) {
                // Point into the value: the attribute's location is that of its name, then ="
                SourceLocation where = a.valueLocation;
                where.column += static_cast<int>(std::string("value=\"").size() + e.offset());
                std::string described;
                for (size_t i = 0; i < n; ++i) described += (i ? ", " : "") + sweep.parameters[i].name + "=" + v.values[i];
                throw SceneError(where, "<Set path=\"" + a.path + "\">: " + e.what() + " (variant " + std::to_string(k) + ": " + described + ")");
            }
        }
        variants.push_back(std::move(v));
    }
    return variants;
}

}  // namespace soro::sweep
