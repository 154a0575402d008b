// Materials turn a surface hit into a BSDF (pbrt-v4 chapter 10.5). Objects go in the caller's ScratchBuffer.
#pragma once

#include <map>
#include <memory>
#include <string>

#include "base/memory.h"
#include "host/core/interaction.h"
#include "host/materials/bsdf.h"
#include "host/materials/normal_map.h"
#include "host/parser/params.h"
#include "host/textures/texture.h"

namespace lc {

class Material {
  public:
    virtual ~Material() = default;
    // The material that actually shades this hit: "mix" picks one of its two by a deterministic hash of the
    // hit (as pbrt-v4 does); others return themselves.
    virtual const Material* resolve(const SurfaceInteraction& si) const { (void)si; return this; }
    // Empty BSDF for "interface". The BSDF's frame holds the shading normal, which a normal map may have
    // changed from si.ns: integrators take cosines against bsdf.shadingNormal().
    virtual BSDF getBSDF(const SurfaceInteraction& si, ScratchBuffer& scratch) const = 0;
    // True when every lobe is diffuse (lets integrators and lightcuts skip glossy machinery).
    virtual bool isDiffuseOnly() const { return false; }
    // True, with its reflectance (clamped to [0, 1] as getBSDF clamps it), for a "diffuse" material whose
    // reflectance is constant and that has no normal map: the path tracer shades it without a BSDF object.
    virtual bool constantDiffuseReflectance(RGB* /*r*/) const { return false; }
    virtual std::string toString() const = 0;
    // "string normalmap" (null: none).
    void setNormalMap(std::shared_ptr<const NormalMap> map) { normalMap_ = std::move(map); }

  protected:
    bool hasNormalMap() const { return normalMap_ != nullptr; }
    // The BSDF of bxdf in the shading frame at si: si.ns, or the normal map's normal there, and si.dpdu.
    BSDF makeBSDF(const SurfaceInteraction& si, const BxDF* bxdf) const {
        if (!normalMap_) return BSDF(si.ns, si.dpdu, bxdf);
        return BSDF(normalMap_->perturb(si.ns, si.dpdu, si.uv), si.dpdu, bxdf);
    }

  private:
    std::shared_ptr<const NormalMap> normalMap_;
};

using NamedMaterials = std::map<std::string, std::shared_ptr<Material>>;

// Material "type" ... / MakeNamedMaterial "name" "string type" ...: diffuse, conductor, dielectric,
// thindielectric, coateddiffuse, coatedconductor, diffusetransmission, mix, interface.
// `named` resolves the materials a "mix" names; a relative "normalmap" file is looked up in baseDir (the scene
// file's folder). Unknown type or bad parameters: SceneError.
std::shared_ptr<Material> createMaterial(const std::string& type, const ParameterDictionary& params,
                                         const NamedTextures& textures, const NamedMaterials& named,
                                         const FileLoc& loc, const std::string& baseDir = "");

}  // namespace lc
