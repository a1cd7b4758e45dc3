// The model's own specular (VERTEX_KD, lighteditor/io/models.py Mesh.spec): OBJ/MTL Ks and
// Ns, glTF metallic-roughness mapped to Phong (docs/lighting-model.md). Mirrored in
// lighteditor/reference/model_kd.py as model_specular.

// ks and the exponent: the mesh's own where it has them (spec.rgb >= 0: its ks; spec.w > 0:
// its exponent), else the preset's.
void model_specular(vec4 spec) {
    g_ks = spec.x >= 0.0 ? spec.xyz : u_ks;
    g_shininess = spec.w > 0.0 ? spec.w : u_shininess;
}
