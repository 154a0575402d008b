// A material for the bound tests and the mock hosts: the lobe description the bounds take (MaterialLobes) and
// the same lobes for the independent reference (bound_test_util.h), built together so they cannot disagree.
#pragma once

#include "bounds/material_bounds.h"
#include "tests/bounds/bound_test_util.h"

namespace lc {
namespace bt {

// A material: the description for the bound and the same lobes for the reference.
struct Material {
    MaterialLobes lobes;
    RefLobes ref;
    // A GGX lobe (transmission: eta = the far side's relative IOR); with coatEta > 1, a reflection lobe under a
    // coat of that relative IOR (a coated conductor's base).
    void addGGX(double ax, double ay, double scale, bool transmission, double eta, double coatEta = 0) {
        MaterialLobes::Microfacet m;
        m.alphaX = float(ax);
        m.alphaY = float(ay);
        m.scale = float(scale);
        m.transmission = transmission;
        m.eta = float(eta);
        m.coatEta = float(coatEta);
        lobes.addMicrofacet(m);
        RefLobes::Mf f;  // the same float values, so both describe exactly one lobe
        f.ax = m.alphaX;
        f.ay = m.alphaY;
        f.scale = m.scale;
        f.transmission = transmission;
        f.eta = m.eta;
        f.coatEta = m.coatEta;
        ref.mf.push_back(f);
    }
    void addCoatedGGX(double ax, double ay, double scale, double coatEta) {
        addGGX(ax, ay, scale, false, 1, coatEta);
    }
    void setDiffuse(double R, double T) {
        lobes.diffuseReflectance = float(R);
        lobes.diffuseTransmittance = float(T);
        ref.R = lobes.diffuseReflectance;
        ref.T = lobes.diffuseTransmittance;
    }
};

}  // namespace bt
}  // namespace lc
