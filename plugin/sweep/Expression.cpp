#include "sweep/Expression.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

namespace soro::sweep {

namespace {

// Recursive descent over the grammar
//   sum     = product { ("+" | "-") product }
//   product = unary { ("*" | "/") unary }
//   unary   = "-" unary | power
//   power   = atom [ "^" unary ]
//   atom    = number | name | name "(" sum { "," sum } ")" | "(" sum ")"
class Parser {
public:
    Parser(const std::string& text, const Variables& variables) : text_(text), variables_(variables) {}

    double parseAll() {
        double value = parseSum();
        skipSpace();
        if (pos_ < text_.size()) fail("unexpected '" + std::string(1, text_[pos_]) + "'");
        return value;
    }

private:
    [[noreturn]] void fail(const std::string& message) const { throw ExpressionError(pos_, message); }

    void skipSpace() {
        while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_]))) ++pos_;
    }
    bool accept(char c) {
        skipSpace();
        if (pos_ < text_.size() && text_[pos_] == c) {
            ++pos_;
            return true;
        }
        return false;
    }

    double parseSum() {
        double value = parseProduct();
        for (;;) {
            if (accept('+')) value += parseProduct();
            else if (accept('-')) value -= parseProduct();
            else return value;
        }
    }
    double parseProduct() {
        double value = parseUnary();
        for (;;) {
            if (accept('*')) value *= parseUnary();
            else if (accept('/')) value /= parseUnary();
            else return value;
        }
    }
    double parseUnary() {
        if (accept('-')) return -parseUnary();
        if (accept('+')) return parseUnary();
        return parsePower();
    }
    double parsePower() {
        double base = parseAtom();
        if (accept('^')) return std::pow(base, parseUnary());
        return base;
    }
    double parseAtom() {
        skipSpace();
        if (pos_ >= text_.size()) fail("expected a number, a name or '(' at the end of the expression");
        char c = text_[pos_];
        if (accept('(')) {
            double value = parseSum();
            if (!accept(')')) fail("expected ')'");
            return value;
        }
        if (std::isdigit(static_cast<unsigned char>(c)) || c == '.') return parseNumber();
        if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') return parseName();
        fail("unexpected '" + std::string(1, c) + "'");
    }
    double parseNumber() {
        double value = 0;
        const char* begin = text_.data() + pos_;
        auto [end, ec] = std::from_chars(begin, text_.data() + text_.size(), value);
        if (ec != std::errc()) fail("bad number");
        pos_ += static_cast<size_t>(end - begin);
        return value;
    }
    double parseName() {
        const size_t start = pos_;
        while (pos_ < text_.size() && (std::isalnum(static_cast<unsigned char>(text_[pos_])) || text_[pos_] == '_')) ++pos_;
        const std::string name = text_.substr(start, pos_ - start);
        if (accept('(')) return parseCall(name, start);
        if (name == "pi") return M_PI;
        auto it = variables_.find(name);
        if (it == variables_.end()) {
            std::string known;
            for (const auto& [n, v] : variables_) known += (known.empty() ? "" : ", ") + n;
            pos_ = start;
            fail("unknown name '" + name + "' (parameters: " + (known.empty() ? "none" : known) + "; constant: pi)");
        }
        return it->second;
    }
    double parseCall(const std::string& name, size_t start) {
        std::vector<double> args;
        if (!accept(')')) {
            do args.push_back(parseSum());
            while (accept(','));
            if (!accept(')')) fail("expected ')' or ',' in the arguments of " + name);
        }
        auto want = [&](size_t n) {
            if (args.size() != n) {
                pos_ = start;
                fail(name + " takes " + std::to_string(n) + " argument" + (n == 1 ? "" : "s") + ", got " + std::to_string(args.size()));
            }
        };
        using F1 = double (*)(double);
        static const std::pair<const char*, F1> unary[] = {
            {"sin", [](double x) { return std::sin(x); }},   {"cos", [](double x) { return std::cos(x); }},
            {"tan", [](double x) { return std::tan(x); }},   {"asin", [](double x) { return std::asin(x); }},
            {"acos", [](double x) { return std::acos(x); }}, {"atan", [](double x) { return std::atan(x); }},
            {"sqrt", [](double x) { return std::sqrt(x); }}, {"abs", [](double x) { return std::abs(x); }},
            {"exp", [](double x) { return std::exp(x); }},   {"log", [](double x) { return std::log(x); }},
        };
        for (const auto& [n, f] : unary)
            if (name == n) {
                want(1);
                return f(args[0]);
            }
        if (name == "atan2") {
            want(2);
            return std::atan2(args[0], args[1]);
        }
        if (name == "min" || name == "max") {
            want(2);
            return name == "min" ? std::min(args[0], args[1]) : std::max(args[0], args[1]);
        }
        pos_ = start;
        fail("unknown function '" + name + "' (sin cos tan asin acos atan atan2 sqrt abs exp log min max)");
    }

    const std::string& text_;
    const Variables& variables_;
    size_t pos_ = 0;
};

}  // namespace

std::string formatShortest(double value) {
    char buffer[32];
    auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, value);
    return std::string(buffer, ec == std::errc() ? end : buffer);
}

double evaluateExpression(const std::string& expression, const Variables& variables) {
    double value = Parser(expression, variables).parseAll();
    if (!std::isfinite(value)) throw ExpressionError(0, "'" + expression + "' is not finite (" + formatShortest(value) + ")");
    return value;
}

std::string expandTemplate(const std::string& text, const Variables& variables) {
    std::string out;
    for (size_t i = 0; i < text.size(); ++i) {
        const char c = text[i];
        if ((c == '{' || c == '}') && i + 1 < text.size() && text[i + 1] == c) {
            out += c;
            ++i;
        } else if (c == '{') {
            const size_t close = text.find('}', i + 1);
            if (close == std::string::npos) throw ExpressionError(i, "'{' without a closing '}'");
            try {
                out += formatShortest(evaluateExpression(text.substr(i + 1, close - i - 1), variables));
            } catch (const ExpressionError& e) {
                throw ExpressionError(i + 1 + e.offset(), e.what());
            }
            i = close;
        } else if (c == '}') {
            throw ExpressionError(i, "'}' without an opening '{' (write '}}' for a brace)");
        } else {
            out += c;
        }
    }
    return out;
}

}  // namespace soro::sweep
