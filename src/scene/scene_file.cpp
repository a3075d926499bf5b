// Scene JSON parsing and validation. Every error names the file and the field, on one line,
// because the user's only way to fix a scene is to find that field in the text.
#include "scene/scene_file.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <initializer_list>
#include <limits>
#include <numbers>
#include <optional>
#include <set>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "scene/area_lights.h"
#include "scene/bounded_read.h"
#include "scene/camera.h"
#include "scene/gltf_scene.h"
#include "scene/json_nesting.h"
#include "scene/lights.h"
#include "scene/message_format.h"
#include "scene/scene_budget.h"

namespace scene {
namespace {

using Json = nlohmann::json;
constexpr double inf = std::numeric_limits<double>::infinity();

// ---- message formatting -------------------------------------------------------------------------

// A JSON value as it appears in a message: dump() escapes control characters, so it stays on one
// line, and long values are cut so a stray blob cannot flood the terminal.
std::string show(const Json& value) {
    std::string s = value.dump(-1, ' ', false, Json::error_handler_t::replace);
    constexpr std::size_t max_len = 40;
    if (s.size() <= max_len) return s;
    std::size_t cut = max_len - 3;
    while (cut > 0 && (static_cast<unsigned char>(s[cut]) & 0xC0) == 0x80) --cut;  // whole UTF-8 chars
    return s.substr(0, cut) + "...";
}

bool is_plain_key(std::string_view key) {
    return !key.empty() && std::all_of(key.begin(), key.end(), [](char c) {
        return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
    });
}

// "a.b" for ordinary keys; anything odd is quoted ("a[\"x y\"]") so the path stays readable.
std::string join_key(const std::string& path, std::string_view key) {
    if (!is_plain_key(key)) return path + "[" + show(Json(std::string(key))) + "]";
    return path.empty() ? std::string(key) : path + "." + std::string(key);
}

std::string join_index(const std::string& path, std::size_t index) { return path + "[" + std::to_string(index) + "]"; }

// ---- numeric ranges -----------------------------------------------------------------------------

struct Range {
    double lo = -inf, hi = inf;
    bool lo_open = false, hi_open = false;  // whether the bound itself is excluded

    bool contains(double x) const { return (lo_open ? x > lo : x >= lo) && (hi_open ? x < hi : x <= hi); }
    std::string describe() const {
        if (hi == inf) return (lo_open ? "> " : ">= ") + format_number(lo);
        if (lo == -inf) return (hi_open ? "< " : "<= ") + format_number(hi);
        return std::string("in ") + (lo_open ? "(" : "[") + format_number(lo) + ", " + format_number(hi) +
               (hi_open ? ")" : "]");
    }
};

Range at_least(double lo) { return {lo, inf, false, false}; }
// Upper limits that keep every value finite once the GPU converts it to float and sums many lights
// (float overflows at 3.4e38; 1/r^2 reaches 1e8 at MIN_LIGHT_DISTANCE).
constexpr double max_radiance = 1e12;          // colours, intensities, their products
constexpr double max_weight = 1e6;             // alpha, beta, gamma, and kl, kq
constexpr double max_shininess = 1e4;          // s^m of an s that float rounds up past 1 stays finite
constexpr double min_kc = 1e-6;                // polynomial attenuation stays <= 1e6
constexpr double min_range = min_light_range;  // a shorter range is no light at all
constexpr double max_coordinate = 1e9;         // positions and sizes: float keeps them, and their squares, finite
Range radiance_range() { return {0.0, max_radiance, false, false}; }
Range coordinate() { return {-max_coordinate, max_coordinate, false, false}; }
Range extent() { return {0.0, max_coordinate, true, false}; }
Range between(double lo, double hi) { return {lo, hi, false, false}; }
Range strictly_between(double lo, double hi) { return {lo, hi, true, true}; }

// ---- the cursor ---------------------------------------------------------------------------------

// A JSON value together with its path in the file. Every typed read validates and, on failure,
// throws a SceneError naming the file and the path.
class Field {
public:
    Field(const Json& value, std::string path, const std::string& source)
        : value_(&value), path_(std::move(path)), source_(&source) {}

    const Json& json() const { return *value_; }
    const std::string& path() const { return path_; }
    const std::string& source() const { return *source_; }

    [[noreturn]] void fail(const std::string& problem) const { fail_path(path_, problem); }
    // For problems with a key of this object that may be absent (missing, or a default in conflict).
    [[noreturn]] void fail_at(std::string_view key, const std::string& problem) const {
        fail_path(join_key(path_, key), problem);
    }
    [[noreturn]] void fail_type(const std::string& expected) const {
        fail("must be " + expected + " (got " + value_->type_name() + ")");
    }

    Field member(const Json& value, std::string_view key) const { return Field(value, join_key(path_, key), *source_); }
    Field element(std::size_t index) const { return Field((*value_)[index], join_index(path_, index), *source_); }

    double number(Range range = {}) const {
        if (!value_->is_number()) fail_type("a number");
        const double x = value_->get<double>();
        // JSON has no infinity, but nlohmann turns an overflowing literal such as 1e999 into one.
        if (!std::isfinite(x)) fail("must be a finite number (got a literal that overflows a double)");
        if (!range.contains(x)) fail("must be " + range.describe() + " (got " + show(*value_) + ")");
        return x;
    }

    // An integral JSON number: 2, 2.0 and 2e0 are accepted, 2.5 is not.
    std::uint64_t integer(std::uint64_t lo, std::uint64_t hi) const {
        if (!value_->is_number()) fail_type("an integer");
        auto out_of_range = [&]() {
            fail("must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "] (got " + show(*value_) +
                 ")");
        };
        std::uint64_t v = 0;
        if (value_->is_number_unsigned()) {
            v = value_->get<std::uint64_t>();
        } else if (value_->is_number_integer()) {
            out_of_range();  // nlohmann stores non-negative integers as unsigned: this one is < 0
        } else {
            const double x = value_->get<double>();
            if (!std::isfinite(x)) fail("must be a finite number (got a literal that overflows a double)");
            if (x != std::floor(x)) fail("must be an integer (got " + show(*value_) + ")");
            if (x < 0.0 || x >= 0x1p64) out_of_range();
            v = static_cast<std::uint64_t>(x);
        }
        if (v < lo || v > hi) out_of_range();
        return v;
    }

    bool boolean() const {
        if (!value_->is_boolean()) fail_type("a boolean (true or false)");
        return value_->get<bool>();
    }

    std::string string() const {
        if (!value_->is_string()) fail_type("a string");
        return value_->get<std::string>();
    }

    // One of a fixed set of strings, mapped to an enum value.
    template <class E>
    E choice(std::initializer_list<std::pair<std::string_view, E>> options) const {
        std::string names;
        for (const auto& [name, e] : options) names += (names.empty() ? "\"" : ", \"") + std::string(name) + "\"";
        if (!value_->is_string()) fail_type("one of " + names);
        const auto& s = value_->get_ref<const std::string&>();
        for (const auto& [name, e] : options)
            if (name == s) return e;
        fail("must be one of " + names + " (got " + show(*value_) + ")");
    }

    // Exactly three numbers, each in `range`.
    glm::dvec3 vec3(Range range = {}) const {
        if (!value_->is_array()) fail_type("an array of 3 numbers");
        if (value_->size() != 3)
            fail("must be an array of 3 numbers (got an array of " + std::to_string(value_->size()) + ")");
        glm::dvec3 v;
        for (int i = 0; i < 3; ++i) v[i] = element(i).number(range);
        return v;
    }

    std::vector<Field> elements() const {
        if (!value_->is_array()) fail_type("an array");
        std::vector<Field> out;
        for (std::size_t i = 0; i < value_->size(); ++i) out.push_back(element(i));
        return out;
    }

private:
    [[noreturn]] void fail_path(const std::string& path, const std::string& problem) const {
        throw SceneError(*source_ + ": " + (path.empty() ? "" : path + ": ") + problem);
    }

    const Json* value_;
    std::string path_;
    const std::string* source_;
};

// The members of a JSON object. Construction rejects any key outside `allowed`, so a misspelt
// key is an error instead of a silently ignored setting.
class Members {
public:
    Members(const Field& field, std::initializer_list<std::string_view> allowed) : field_(field) {
        if (!field.json().is_object()) {
            if (field.path().empty())
                field.fail("the top level must be a JSON object (got " + std::string(field.json().type_name()) + ")");
            field.fail_type("an object");
        }
        for (const auto& [key, value] : field.json().items()) {
            if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
            std::string names;
            for (std::string_view a : allowed) names += (names.empty() ? "" : ", ") + std::string(a);
            field.fail_at(key, "unknown key (expected one of: " + names + ")");
        }
    }

    std::optional<Field> find(std::string_view key) const {
        const auto it = field_.json().find(key);
        if (it == field_.json().end()) return std::nullopt;
        return field_.member(*it, key);
    }

    Field require(std::string_view key, const std::string& what) const {
        if (auto f = find(key)) return *f;
        field_.fail_at(key, "is required (" + what + ")");
    }

private:
    Field field_;
};

// ---- JSON text ----------------------------------------------------------------------------------

// A SAX pass over the text before the DOM is built, for what the DOM cannot report: nlohmann
// silently keeps the last of duplicate keys (a scene that sets a field twice is almost always a
// mistake), and it rejects an overflowing literal such as 1e999 without saying which field it was.
// Both need the path, so this pass tracks it.
class SyntaxCheck : public nlohmann::json_sax<Json> {
public:
    SyntaxCheck(std::string_view text, const std::string& source) : text_(text), source_(source) {}

    // The first problem found, as a full message; empty if the text is fine.
    const std::string& error() const { return error_; }

    bool null() override { return element_done(); }
    bool boolean(bool) override { return element_done(); }
    bool number_integer(number_integer_t) override { return element_done(); }
    bool number_unsigned(number_unsigned_t) override { return element_done(); }
    bool number_float(number_float_t, const string_t&) override { return element_done(); }
    bool string(string_t&) override { return element_done(); }
    bool binary(binary_t&) override { return element_done(); }
    bool start_object(std::size_t) override { return push(true); }
    bool start_array(std::size_t) override { return push(false); }
    bool end_object() override { return pop(); }
    bool end_array() override { return pop(); }

    bool key(string_t& key) override {
        Frame& top = stack_.back();
        top.key = key;
        if (top.keys.insert(key).second) return true;
        return fail(value_path(), "duplicate key");
    }

    bool parse_error(std::size_t position, const std::string& last_token, const Json::exception& ex) override {
        if (ex.id == 406)  // out_of_range.406: number overflow
            return fail(value_path(), "must be a finite number (got " + last_token + ", which overflows a double)");
        const auto [line, column] = line_column(position);
        return fail("line " + std::to_string(line) + ", column " + std::to_string(column), parse_error_reason(ex.what()));
    }

private:
    struct Frame {
        bool is_object;
        std::set<std::string> keys;  // objects: keys seen so far
        std::string key;             // objects: key of the member being parsed
        std::size_t index;           // arrays: index of the element being parsed
    };

    bool push(bool is_object) {
        stack_.push_back({is_object, {}, {}, 0});
        return true;
    }
    bool pop() {
        stack_.pop_back();
        return element_done();
    }
    bool element_done() {
        if (!stack_.empty() && !stack_.back().is_object) ++stack_.back().index;
        return true;
    }
    bool fail(const std::string& where, const std::string& problem) {
        error_ = source_ + ": " + (where.empty() ? "" : where + ": ") + problem;
        return false;  // stops the parse
    }

    // Path of the value being parsed, as Field spells it.
    std::string value_path() const {
        std::string path;
        for (const Frame& f : stack_) path = f.is_object ? join_key(path, f.key) : join_index(path, f.index);
        return path;
    }

    // 1-based line and column of the character the parser stopped at (`position` counts
    // characters read, so it is one past it).
    std::pair<std::size_t, std::size_t> line_column(std::size_t position) const {
        const std::size_t pos = std::min(position == 0 ? 0 : position - 1, text_.size());
        const std::string_view before = text_.substr(0, pos);
        const auto line = 1 + static_cast<std::size_t>(std::count(before.begin(), before.end(), '\n'));
        const std::size_t last_newline = before.rfind('\n');
        const std::size_t column = last_newline == std::string_view::npos ? pos + 1 : pos - last_newline;
        return {line, column};
    }

    // nlohmann's what() reads "[json.exception.parse_error.101] parse error at line 1, column 5:
    // syntax error while parsing value - ..."; keep only the reason after the position.
    static std::string parse_error_reason(std::string_view what) {
        const std::size_t at = what.find("parse error");
        const std::size_t colon = at == std::string_view::npos ? at : what.find(": ", at);
        std::string reason(colon == std::string_view::npos ? what : what.substr(colon + 2));
        std::replace(reason.begin(), reason.end(), '\n', ' ');
        return reason;
    }

    std::string_view text_;
    const std::string& source_;
    std::string error_;
    std::vector<Frame> stack_;
};

Json parse_json(std::string_view text, const std::string& source) {
    const bool blank =
        std::all_of(text.begin(), text.end(), [](char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; });
    if (blank) throw SceneError(source + ": file is empty (a scene is a JSON object; {} is the smallest valid one)");

    check_json_nesting(text, source);
    SyntaxCheck check(text, source);
    if (!Json::sax_parse(text.begin(), text.end(), &check)) throw SceneError(check.error());
    try {
        return Json::parse(text.begin(), text.end());
    } catch (const Json::exception& e) {  // not expected after the SAX pass; still one line, not a crash
        throw SceneError(source + ": invalid JSON: " + e.what());
    }
}

// ---- vector checks ------------------------------------------------------------------------------

// Unit vector along v, or nothing for v = 0. Scaling by the largest component first keeps the
// length from overflowing or underflowing for extreme but finite inputs.
std::optional<glm::dvec3> unit(glm::dvec3 v) {
    const double m = std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z)});
    if (!(m > 0.0) || !std::isfinite(m)) return std::nullopt;
    return glm::normalize(v / m);
}

// min <= max per component; the error sits on the max key so the message reads naturally.
void check_ordered(const Field& parent, std::string_view min_key, std::string_view max_key, glm::dvec3 lo, glm::dvec3 hi) {
    for (int i = 0; i < 3; ++i) {
        if (lo[i] <= hi[i]) continue;
        parent.fail_at(max_key, "must be >= " + std::string(min_key) + " in every component (got " + std::string(max_key) +
                                    "[" + std::to_string(i) + "] = " + format_number(hi[i]) + " < " + std::string(min_key) +
                                    "[" + std::to_string(i) + "] = " + format_number(lo[i]) + ")");
    }
}

// ---- the sections -------------------------------------------------------------------------------

void read_image(const Field& field, Scene& s) {
    const Members o(field, {"width", "height", "exposure"});
    if (auto f = o.find("width")) s.width = static_cast<int>(f->integer(1, 16384));
    if (auto f = o.find("height")) s.height = static_cast<int>(f->integer(1, 16384));
    if (auto f = o.find("exposure")) s.exposure = f->number({1e-6, 1e6});
}

// size and the matrices: what a render's scene.json adds, derived from the rest (read_scene takes size).
Members camera_members(const Field& field) {
    return Members(field, {"position", "target", "up", "fov_y", "near", "far", "size", "view_matrix", "projection_matrix"});
}

Camera read_camera(const Field& field) {
    const Members o = camera_members(field);
    Camera c;
    if (auto f = o.find("position")) c.position = f->vec3(coordinate());
    if (auto f = o.find("target")) c.target = f->vec3(coordinate());
    if (auto f = o.find("up")) c.up = f->vec3();
    if (auto f = o.find("fov_y")) c.fov_y_deg = f->number(strictly_between(0.0, 180.0));
    if (auto f = o.find("near")) c.near_plane = f->number(extent());
    if (auto f = o.find("far")) c.far_plane = f->number(extent());

    if (!(c.near_plane < c.far_plane))
        field.fail_at("far", "must be > near (got far = " + format_number(c.far_plane) +
                                 ", near = " + format_number(c.near_plane) + ")");
    const glm::dvec3 view = c.target - c.position;
    const auto dir = unit(view);
    if (!dir) {
        if (view == glm::dvec3(0.0)) field.fail_at("target", "must differ from position");
        field.fail_at("target", "is too far from position (the distance overflows a double)");
    }
    const auto up = unit(c.up);
    if (!up) field.fail_at("up", "must be non-zero");
    // lookAt needs a side vector cross(dir, up); near-parallel vectors make it meaningless.
    if (glm::length(glm::cross(*dir, *up)) < 1e-6)
        field.fail_at("up", "must not be parallel to the view direction (target - position)");
    return c;
}

Shading read_shading(const Field& field) {
    const Members o(field, {"specular", "alpha", "beta", "gamma", "ambient"});
    Shading s;
    if (auto f = o.find("specular"))
        s.specular =
            f->choice<SpecularModel>({{"phong", SpecularModel::phong}, {"blinn-phong", SpecularModel::blinn_phong}});
    if (auto f = o.find("alpha")) s.alpha = f->number(between(0.0, max_weight));
    if (auto f = o.find("beta")) s.beta = f->number(between(0.0, max_weight));
    if (auto f = o.find("gamma")) s.gamma = f->number(between(0.0, max_weight));
    if (auto f = o.find("ambient")) s.ambient = f->vec3(radiance_range());
    return s;
}

// "attenuation", and deferred-tree's settings, which scene files keep there, into `tree_error` and
// `tree_min_lights`.
Attenuation read_attenuation(const Field& field, double& tree_error, int& tree_min_lights) {
    const Members o(field, {"model", "kc", "kl", "kq", "cutoff", "tree_error", "tree_min_lights"});
    Attenuation a;
    if (auto f = o.find("model"))
        a.model = f->choice<AttenuationModel>({{"none", AttenuationModel::none},
                                               {"inverse-square", AttenuationModel::inverse_square},
                                               {"polynomial", AttenuationModel::polynomial}});
    if (auto f = o.find("kc")) a.kc = f->number(between(0.0, max_weight));
    if (auto f = o.find("kl")) a.kl = f->number(between(0.0, max_weight));
    if (auto f = o.find("kq")) a.kq = f->number(between(0.0, max_weight));
    if (auto f = o.find("cutoff")) a.cutoff = f->number(at_least(0.0));
    if (auto f = o.find("tree_error")) tree_error = f->number(between(0.0, 1.0));
    if (auto f = o.find("tree_min_lights"))
        tree_min_lights = static_cast<int>(f->integer(0, std::numeric_limits<int>::max()));
    // kc > 0 keeps 1/(kc + kl r + kq r^2) finite at r = 0 (and implies kc + kl + kq > 0).
    if (a.model == AttenuationModel::polynomial && !(a.kc >= min_kc))
        field.fail_at("kc", "must be >= 1e-06 for the polynomial model, so attenuation stays finite at r = 0 (got " +
                                format_number(a.kc) + ")");
    return a;
}

Fog read_fog(const Field& field) {
    const Members o(field, {"enabled", "start", "end", "color"});
    Fog fog;
    if (auto f = o.find("enabled")) fog.enabled = f->boolean();
    if (auto f = o.find("start")) fog.start = f->number(at_least(0.0));
    if (auto f = o.find("end")) fog.end = f->number(at_least(0.0));
    if (auto f = o.find("color")) fog.color = f->vec3(radiance_range());
    if (fog.end < fog.start)
        field.fail_at(
            "end", "must be >= start (got end = " + format_number(fog.end) + ", start = " + format_number(fog.start) + ")");
    return fog;
}

Material read_material(const Field& field) {
    const Members o(field, {"albedo", "specular", "shininess"});
    Material m;
    if (auto f = o.find("albedo")) m.albedo = f->vec3(between(0.0, 1.0));
    if (auto f = o.find("specular")) m.specular = f->vec3(between(0.0, 1.0));
    if (auto f = o.find("shininess")) m.shininess = f->number(between(0.0, max_shininess));  // m = 0: uniform specular
    return m;
}

Object read_object(const Field& field) {
    const Members o(field,
                    {"name", "type", "radius", "size", "tessellation", "translation", "rotation", "scale", "material"});
    Object obj;
    obj.kind = o.require("type", "\"sphere\" or \"plane\"")
                   .choice<MeshKind>({{"sphere", MeshKind::sphere}, {"plane", MeshKind::plane}});
    const bool sphere = obj.kind == MeshKind::sphere;
    if (auto f = o.find("name")) obj.name = f->string();
    if (auto f = o.find("radius")) {
        if (!sphere) f->fail("only spheres have a radius (a plane has a size)");
        obj.radius = f->number(extent());
    }
    if (auto f = o.find("size")) {
        if (sphere) f->fail("only planes have a size (a sphere has a radius)");
        obj.size = f->number(extent());
    }
    if (auto f = o.find("tessellation")) obj.tessellation = static_cast<int>(f->integer(sphere ? 3 : 1, 4096));
    if (auto f = o.find("translation")) obj.translation = f->vec3(coordinate());
    if (auto f = o.find("rotation")) obj.rotation_deg = f->vec3();
    if (auto f = o.find("scale")) obj.scale = f->vec3(extent());
    if (auto f = o.find("material")) obj.material = read_material(*f);
    return obj;
}

void read_light(const Field& field, Scene& s) {
    enum class Type { point, directional };
    const Members o(field, {"type", "position", "direction", "normal", "color", "intensity", "range"});
    const Type type = o.require("type", "\"point\" or \"directional\"")
                          .choice<Type>({{"point", Type::point}, {"directional", Type::directional}});

    glm::dvec3 color(1.0);
    double intensity = 1.0;
    if (auto f = o.find("color")) color = f->vec3(radiance_range());
    if (auto f = o.find("intensity")) intensity = f->number(radiance_range());
    const glm::dvec3 radiance = color * intensity;
    if (std::max({radiance.x, radiance.y, radiance.z}) > max_radiance)
        field.fail_at("intensity", "color * intensity must be <= 1e+12 (got " +
                                       format_number(std::max({radiance.x, radiance.y, radiance.z})) + ")");

    if (type == Type::point) {
        if (auto f = o.find("direction"))
            f->fail("only directional lights have a direction (a point light has a position)");
        PointLight light;
        light.position = o.require("position", "a point light needs a position").vec3(coordinate());
        light.color = radiance;
        if (auto f = o.find("range"); f && !f->json().is_null()) light.range = f->number(at_least(min_range));
        if (auto f = o.find("normal"); f && !f->json().is_null()) {
            const auto n = unit(f->vec3());
            if (!n) f->fail("must be non-zero (the direction an oriented light faces)");
            light.normal = quantized_normal(*n);
        }
        s.point_lights.push_back(light);
    } else {
        if (auto f = o.find("position")) f->fail("only point lights have a position (a directional light has a direction)");
        if (auto f = o.find("range"); f && !f->json().is_null()) f->fail("only point lights have a range");
        if (auto f = o.find("normal"); f && !f->json().is_null()) f->fail("only point lights have a normal");
        const Field f = o.require("direction", "a directional light needs a direction");
        const auto dir = unit(f.vec3());
        if (!dir) f.fail("must be non-zero");
        DirectionalLight light;
        light.direction = *dir;
        light.color = radiance;
        s.directional_lights.push_back(light);
    }
}

LightGenerator read_light_generator(const Field& field) {
    const Members o(field,
                    {"count", "seed", "bounds", "color_min", "color_max", "intensity_min", "intensity_max", "motion"});
    LightGenerator g;
    if (auto f = o.find("count")) g.count = static_cast<int>(f->integer(0, 1000000));
    if (auto f = o.find("seed")) g.seed = f->integer(0, std::numeric_limits<std::uint64_t>::max());
    if (auto f = o.find("bounds")) {
        const Members b(*f, {"min", "max"});
        if (auto m = b.find("min")) g.bounds_min = m->vec3(coordinate());
        if (auto m = b.find("max")) g.bounds_max = m->vec3(coordinate());
        check_ordered(*f, "min", "max", g.bounds_min, g.bounds_max);
    }
    if (auto f = o.find("color_min")) g.color_min = f->vec3(radiance_range());
    if (auto f = o.find("color_max")) g.color_max = f->vec3(radiance_range());
    check_ordered(field, "color_min", "color_max", g.color_min, g.color_max);
    if (auto f = o.find("intensity_min")) g.intensity_min = f->number(radiance_range());
    if (auto f = o.find("intensity_max")) g.intensity_max = f->number(radiance_range());
    if (g.intensity_min > g.intensity_max)
        field.fail_at("intensity_max", "must be >= intensity_min (got intensity_max = " + format_number(g.intensity_max) +
                                           ", intensity_min = " + format_number(g.intensity_min) + ")");
    const double peak = std::max({g.color_max.x, g.color_max.y, g.color_max.z}) * g.intensity_max;
    if (peak > max_radiance)
        field.fail_at("intensity_max", "color_max * intensity_max must be <= 1e+12 (got " + format_number(peak) + ")");
    if (auto f = o.find("motion")) {
        const Members m(*f, {"type", "speed"});
        g.motion.kind = m.require("type", "\"none\", \"drift\" or \"orbit\"")
                            .choice<MotionKind>(
                                {{"none", MotionKind::none}, {"drift", MotionKind::drift}, {"orbit", MotionKind::orbit}});
        if (auto v = m.find("speed")) g.motion.speed = v->number({0.0, 1e6});
    }
    return g;
}

AreaLight read_area_light(const Field& field) {
    const Members o(field, {"type", "center", "u", "v", "vertices", "normal", "radius", "color", "intensity", "power",
                            "samples", "seed"});
    AreaLight a;
    a.shape = o.require("type", "\"quad\", \"disc\", \"sphere\" or \"triangle\"")
                  .choice<AreaShape>({{"quad", AreaShape::quad},
                                      {"disc", AreaShape::disc},
                                      {"sphere", AreaShape::sphere},
                                      {"triangle", AreaShape::triangle}});
    const char* shape = a.shape == AreaShape::quad     ? "a quad"
                        : a.shape == AreaShape::disc   ? "a disc"
                        : a.shape == AreaShape::sphere ? "a sphere"
                                                       : "a triangle";
    const bool triangle = a.shape == AreaShape::triangle;
    if (auto f = o.find("center"); f && triangle) f->fail("a triangle has vertices, not a center");
    if (!triangle) a.center = o.require("center", std::string(shape) + " needs a center").vec3(coordinate());
    if (auto f = o.find("vertices"); f && !triangle)
        f->fail(std::string("only triangles have vertices (this is ") + shape + ")");
    if (triangle) {
        const Field f = o.require("vertices", "a triangle's three corners");
        const auto corners = f.elements();
        if (corners.size() != 3) f.fail("must be 3 corners (got " + std::to_string(corners.size()) + ")");
        a.center = corners[0].vec3(coordinate());
        a.u = corners[1].vec3(coordinate()) - a.center;
        a.v = corners[2].vec3(coordinate()) - a.center;
        const glm::dvec3 n = glm::cross(a.u, a.v);
        if (!(glm::length(n) > 1e-6 * glm::length(a.u) * glm::length(a.v)) || !std::isfinite(glm::length(n)))
            f.fail("the corners are in a line: the triangle has no area");
        a.normal = glm::normalize(n);
    }
    const auto only = [&](std::string_view key, bool allowed, const char* which) {
        if (auto f = o.find(key); f && !allowed) f->fail(std::string("only ") + which + " (this is " + shape + ")");
    };
    only("u", a.shape == AreaShape::quad, "quads have edges u and v");
    only("v", a.shape == AreaShape::quad, "quads have edges u and v");
    only("normal", a.shape == AreaShape::disc, "discs have a normal (a quad faces u x v, a sphere outwards)");
    only("radius", a.shape == AreaShape::disc || a.shape == AreaShape::sphere, "discs and spheres have a radius");
    if (triangle) {
        // its corners, read above
    } else if (a.shape == AreaShape::quad) {
        a.u = o.require("u", "a quad's first edge").vec3(coordinate());
        a.v = o.require("v", "a quad's second edge").vec3(coordinate());
        const double lengths = glm::length(a.u) * glm::length(a.v);
        const glm::dvec3 n = glm::cross(a.u, a.v);
        // Edges within a millionth of a radian of parallel span no area worth sampling.
        if (!(glm::length(n) > 1e-6 * lengths) || !std::isfinite(glm::length(n)))
            field.fail_at("v", "is parallel to u or zero: the quad has no area");
        a.normal = glm::normalize(n);
    } else {
        a.radius = o.require("radius", std::string(shape) + " needs a radius").number(extent());
        if (a.shape == AreaShape::disc) {
            const Field f = o.require("normal", "the side a disc emits to");
            const auto n = unit(f.vec3());
            if (!n) f.fail("must be non-zero");
            a.normal = *n;
        }
    }
    glm::dvec3 color(1.0);
    if (auto f = o.find("color")) color = f->vec3(radiance_range());
    const auto intensity = o.find("intensity"), power = o.find("power");
    if (intensity && power) power->fail("give intensity (the radiance L_e) or power, not both");
    // One-sided Lambertian emitters send pi L_e A; a sphere's every point does, over 4 pi r^2.
    const double area = area_of(a);
    if (!(area > 0.0) || !std::isfinite(area)) field.fail("has no area (or an area beyond a double)");
    a.radiance = color * (intensity ? intensity->number(radiance_range())
                          : power   ? power->number(radiance_range()) / (std::numbers::pi * area)
                                    : 1.0);
    if (auto f = o.find("samples")) a.samples = static_cast<int>(f->integer(1, max_generated_lights));
    if (auto f = o.find("seed")) a.seed = f->integer(0, std::numeric_limits<std::uint64_t>::max());
    const double peak = std::max({a.radiance.x, a.radiance.y, a.radiance.z});
    if (!(peak * area <= max_radiance))
        field.fail_at(power ? "power" : "intensity",
                      "L_e x area must be <= 1e+12, as a point light's colour (got " + format_number(peak * area) + ")");
    return a;
}

Scene read_scene(const Field& root, const MemoryBudget& budget) {
    // source, textures and warnings: what a render's scene.json adds for people, not read back.
    const Members o(root,
                    {"image", "time", "background", "camera", "shading", "attenuation", "fog", "objects", "lights",
                     "light_generators", "area_lights", "gltf", "gltf_area_lights", "source", "textures", "warnings"});
    Scene s;
    if (auto f = o.find("gltf")) {
        // Relative to the scene file; the file's own camera is used unless "camera" overrides it.
        const std::filesystem::path file = std::filesystem::path(root.source()).parent_path() / f->string();
        GltfImport imported;
        try {
            imported = import_gltf(file.string(), budget);
        } catch (const SceneError& e) {
            f->fail(e.what());  // the glTF's own error, after the scene file and key that named it
        }
        add_gltf(s, std::move(imported), false);
    }
    if (auto f = o.find("image")) read_image(*f, s);
    // A render's scene.json gives the image size as the camera's.
    if (auto f = o.find("camera"); f && !o.find("image"))
        if (auto size = camera_members(*f).find("size")) {
            const auto elements = size->elements();
            if (elements.size() != 2) size->fail("must be [width, height]");
            s.width = static_cast<int>(elements[0].integer(1, 16384));
            s.height = static_cast<int>(elements[1].integer(1, 16384));
        }
    if (auto f = o.find("time")) s.time = f->number(coordinate());
    if (auto f = o.find("background")) s.background = f->vec3(radiance_range());
    if (auto f = o.find("camera")) {
        s.camera = read_camera(*f);
        if (const std::string w = depth_range_warning(s.camera); !w.empty())
            s.warnings.push_back(root.source() + ": " + join_key(f->path(), "near") + ": " + w);
    }
    if (auto f = o.find("shading")) s.shading = read_shading(*f);
    if (auto f = o.find("attenuation")) s.attenuation = read_attenuation(*f, s.tree_error, s.tree_min_lights);
    if (auto f = o.find("fog")) s.fog = read_fog(*f);
    if (auto f = o.find("objects"))
        for (const Field& e : f->elements()) s.objects.push_back(read_object(e));
    if (o.find("gltf") && !o.find("lights") && !o.find("light_generators") && !o.find("area_lights") &&
        !o.find("gltf_area_lights") && s.point_lights.empty() && s.directional_lights.empty())
        s.warnings.push_back(root.source() + ": the scene has no lights (neither the glTF file nor \"lights\")");
    if (auto f = o.find("lights"))
        for (const Field& e : f->elements()) read_light(e, s);
    if (auto f = o.find("light_generators")) {
        std::uint64_t total = 0;
        for (const Field& e : f->elements()) {
            s.light_generators.push_back(read_light_generator(e));
            total += std::uint64_t(s.light_generators.back().count);
            if (total > max_generated_lights)
                e.fail_at("count", "the generators' counts add up to " + std::to_string(total) + ", more than the " +
                                       std::to_string(max_generated_lights) + " generated lights a scene may have");
        }
    }
    if (auto f = o.find("gltf_area_lights")) {
        if (!o.find("gltf")) f->fail("needs a gltf file, whose emissive triangles become the area lights");
        const int samples = int(f->integer(1, max_generated_lights));
        s.area_lights = emissive_area_lights(s.objects, samples);
        if (s.area_lights.empty())
            s.warnings.push_back(root.source() + ": gltf_area_lights: the glTF file has no emissive triangles");
        std::uint64_t total = 0;
        for (const LightGenerator& g : s.light_generators) total += std::uint64_t(g.count);
        for (const AreaLight& a : s.area_lights) total += std::uint64_t(a.samples);
        if (total > max_generated_lights)
            f->fail("its " + std::to_string(s.area_lights.size()) +
                    " emissive triangles (at least one sample each) and the generators make " + std::to_string(total) +
                    " lights, more than the " + std::to_string(max_generated_lights) +
                    " generated lights a scene may have");
    }
    if (auto f = o.find("area_lights")) {
        std::uint64_t total = 0;
        for (const LightGenerator& g : s.light_generators) total += std::uint64_t(g.count);
        for (const AreaLight& a : s.area_lights) total += std::uint64_t(a.samples);
        for (const Field& e : f->elements()) {
            s.area_lights.push_back(read_area_light(e));
            total += std::uint64_t(s.area_lights.back().samples);
            if (total > max_generated_lights)
                e.fail_at("samples", "the generators' counts and the area lights' samples add up to " +
                                         std::to_string(total) + ", more than the " + std::to_string(max_generated_lights) +
                                         " generated lights a scene may have");
        }
    }
    return s;
}

}  // namespace

Scene parse_scene_json(std::string_view text, const std::string& source, const MemoryBudget& budget) {
    const Json json = parse_json(text, source);
    Scene s = read_scene(Field(json, "", source), budget);
    s.source = source;
    return s;
}

Scene load_scene_file(const std::string& path, const MemoryBudget& budget) {
    if (is_gltf_path(path)) return scene_from_gltf(path, budget);
    std::error_code ec;
    // An ifstream opens a directory on Linux and then fails to read; say what is actually wrong.
    if (std::filesystem::is_directory(path, ec)) throw SceneError(path + ": is a directory, not a scene file");
    const BoundedRead file = read_bounded(path, max_scene_file_bytes);
    switch (file.status) {
        case BoundedRead::Status::ok: break;
        case BoundedRead::Status::cannot_open:
            throw SceneError(path + ": cannot open scene file (" + std::strerror(file.error) + ")");
        case BoundedRead::Status::cannot_read:
            throw SceneError(path + ": cannot read scene file (" + std::strerror(file.error) + ")");
        case BoundedRead::Status::too_large:
            throw SceneError(path + ": is larger than the " + format_bytes(max_scene_file_bytes) +
                             " a scene file may have");
    }
    Scene s = parse_scene_json(file.text, path, budget);
    s.files.insert(s.files.begin(), path);
    return s;
}

}  // namespace scene
