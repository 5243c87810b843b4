// Tait equation of state: p(rho), its inverse, the batched form, and pressure clipping.
#include "sph/physics/EquationOfState.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace sph;

TEST(EquationOfState, TaitPressureInverseAndBatchAgree)
{
    const auto eos = EquationOfState::New(Dictionary::parse("type tait; c0 20; gamma 7;", "test"), 1000.0);
    const Real B = 20.0 * 20.0 * 1000.0 / 7.0;
    for (Real rho : {900.0, 999.0, 1000.0, 1003.0, 1100.0}) {
        EXPECT_NEAR(eos->pressure(rho), B * (std::pow(rho / 1000.0, 7.0) - 1.0), 1e-9 * B);
        EXPECT_NEAR(eos->density(eos->pressure(rho)), rho, 1e-10 * rho);
        Real p = 0.0;
        eos->pressures(1, &rho, &p);
        EXPECT_NEAR(p, eos->pressure(rho), 1e-12 * B); // the gamma = 7 fast path
    }
    EXPECT_NEAR(eos->soundSpeed(1000.0), 20.0, 1e-12);
}

TEST(EquationOfState, MinPressureClipsTension)
{
    const auto eos = EquationOfState::New(
        Dictionary::parse("type tait; c0 20; gamma 7; minPressure 0;", "test"), 1000.0);
    EXPECT_EQ(eos->pressure(900.0), 0.0);
    EXPECT_GT(eos->pressure(1010.0), 0.0);
    const Real rho[2] = {950.0, 1050.0};
    Real p[2];
    eos->pressures(2, rho, p);
    EXPECT_EQ(p[0], 0.0);
    EXPECT_NEAR(p[1], eos->pressure(1050.0), 1e-12 * p[1]);
    // Without it, expansion gives tension.
    const auto plain = EquationOfState::New(Dictionary::parse("type tait; c0 20;", "test"), 1000.0);
    EXPECT_LT(plain->pressure(900.0), 0.0);
}

TEST(EquationOfState, BadInputIsAnError)
{
    EXPECT_THROW(EquationOfState::New(Dictionary::parse("type tait; c0 -1;", "f"), 1000.0), Error);
    EXPECT_THROW(EquationOfState::New(Dictionary::parse("type tiat; c0 20;", "f"), 1000.0), Error);
    EXPECT_THROW(EquationOfState::New(Dictionary::parse("type tait; c0 20; gama 7;", "f"), 1000.0), Error);
}
