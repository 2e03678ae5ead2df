#pragma once
// Small arithmetic expressions for sweep files: design parameters expanded into attribute values.
//   numbers (1, 2.5, 1e-3), parameter names, + - * / ^ (power, right-associative), unary -,
//   parentheses, the constant pi and the functions sin cos tan asin acos atan atan2 sqrt abs exp
//   log min max (angles in radians).
// A value template is attribute text with expressions in braces, each replaced by its value:
//   "0 {90 * (118 - height) / 73} {height}"  with height = 60  ->  "0 71.5068493150685 60"
// Errors throw ExpressionError with the offset (0-based, in the text given) of the problem.
#include <map>
#include <stdexcept>
#include <string>

namespace soro::sweep {

class ExpressionError : public std::runtime_error {
public:
    ExpressionError(size_t offset, const std::string& message) : std::runtime_error(message), offset_(offset) {}
    size_t offset() const { return offset_; }

private:
    size_t offset_;
};

using Variables = std::map<std::string, double>;

// The value of `expression` with the variables given; throws ExpressionError (unknown name,
// syntax error, a non-finite result).
double evaluateExpression(const std::string& expression, const Variables& variables);

// A number with the fewest digits that read back to the same double ("71.5068493150685", "60").
std::string formatShortest(double value);

// `text` with every "{expression}" replaced by its value (shortest round-trip formatting);
// "{{" and "}}" stand for literal braces. Offsets in errors are into `text`.
std::string expandTemplate(const std::string& text, const Variables& variables);

}  // namespace soro::sweep
