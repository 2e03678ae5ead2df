// Sweep expressions (sweep/Expression.h) against values worked out by hand, and their errors'
// offsets.
#include "sweep/Expression.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace soro::sweep;

TEST(SweepExpression, ArithmeticPrecedenceAndFunctions) {
    const Variables none;
    EXPECT_DOUBLE_EQ(evaluateExpression("1 + 2 * 3", none), 7);
    EXPECT_DOUBLE_EQ(evaluateExpression("(1 + 2) * 3", none), 9);
    EXPECT_DOUBLE_EQ(evaluateExpression("2 ^ 3 ^ 2", none), 512);  // right-associative
    EXPECT_DOUBLE_EQ(evaluateExpression("-2 ^ 2", none), -4);      // -(2^2)
    EXPECT_DOUBLE_EQ(evaluateExpression("10 - 4 - 3", none), 3);   // left-associative
    EXPECT_DOUBLE_EQ(evaluateExpression("12 / 3 / 2", none), 2);
    EXPECT_DOUBLE_EQ(evaluateExpression("1.5e1 + .5", none), 15.5);
    EXPECT_NEAR(evaluateExpression("sin(pi / 2) + cos(0)", none), 2, 1e-15);
    EXPECT_NEAR(evaluateExpression("atan2(1, 1)", none), M_PI / 4, 1e-15);
    EXPECT_DOUBLE_EQ(evaluateExpression("max(2, 3) + min(2, 3) + abs(-1) + sqrt(16)", none), 10);
    // The Diamond sweep's attachment: the upper beam's centre line at height h.
    EXPECT_DOUBLE_EQ(evaluateExpression("90 * (118 - h) / 73", {{"h", 45}}), 90);
    EXPECT_DOUBLE_EQ(evaluateExpression("90 * (118 - h) / 73", {{"h", 118}}), 0);
}

TEST(SweepExpression, ErrorsPointAtTheProblem) {
    auto offsetOf = [](const std::string& text, const Variables& vars) -> std::pair<size_t, std::string> {
        try {
            evaluateExpression(text, vars);
        } catch (const ExpressionError& e) {
            return {e.offset(), e.what()};
        }
        ADD_FAILURE() << "no error for " << text;
        return {0, ""};
    };
    auto [at, message] = offsetOf("2 * radius + heigth", {{"height", 1}, {"radius", 2}});
    EXPECT_EQ(at, 13u);
    EXPECT_NE(message.find("unknown name 'heigth' (parameters: height, radius"), std::string::npos) << message;
    std::tie(at, message) = offsetOf("1 +", {});
    EXPECT_EQ(at, 3u);
    EXPECT_NE(message.find("expected a number"), std::string::npos) << message;
    std::tie(at, message) = offsetOf("3 )", {});
    EXPECT_EQ(at, 2u);
    std::tie(at, message) = offsetOf("sqrt(1, 2)", {});
    EXPECT_EQ(at, 0u);
    EXPECT_NE(message.find("sqrt takes 1 argument, got 2"), std::string::npos) << message;
    std::tie(at, message) = offsetOf("1 / (2 - 2)", {});
    EXPECT_NE(message.find("not finite"), std::string::npos) << message;
    std::tie(at, message) = offsetOf("cosh(1)", {});
    EXPECT_NE(message.find("unknown function 'cosh'"), std::string::npos) << message;
}

TEST(SweepExpression, TemplatesExpandEveryBrace) {
    EXPECT_EQ(expandTemplate("0 {h} {2 * h}", {{"h", 1.5}}), "0 1.5 3");
    EXPECT_EQ(expandTemplate("{-r} 0 -35", {{"r", 15}}), "-15 0 -35");
    EXPECT_EQ(expandTemplate("no braces", {}), "no braces");
    EXPECT_EQ(expandTemplate("{{literal}}", {}), "{literal}");
    EXPECT_EQ(expandTemplate("{1/3}", {}), "0.3333333333333333");  // shortest round trip
    try {
        expandTemplate("0 {1 + foo} 2", {});
        ADD_FAILURE();
    } catch (const ExpressionError& e) {
        EXPECT_EQ(e.offset(), 7u);  // the 'f' of foo
    }
    try {
        expandTemplate("0 {h 2", {{"h", 1}});
        ADD_FAILURE();
    } catch (const ExpressionError& e) {
        EXPECT_EQ(e.offset(), 2u);
        EXPECT_NE(std::string(e.what()).find("without a closing"), std::string::npos);
    }
}
