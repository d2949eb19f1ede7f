#version 330

layout(std140) uniform Globals
{
    mat4 worldViewProj;
    layout(row_major) mat4 world;
    mat4 bones[4];
    layout(row_major) mat3 normalMatrix;
    layout(row_major) mat4 viewMatrix;
    vec4 lightDir;
    vec4 lantern_pixel_offset;
} globals;

in vec3 v_TEXCOORD0;
in vec4 v_TEXCOORD1;
layout(location = 0) out vec4 o_COLOR0;

void main()
{
    float _111 = clamp(dot(normalize(v_TEXCOORD0), globals.lightDir.xyz), 0.0, 1.0);
    o_COLOR0 = vec4(_111, _111, _111, 1.0) + (v_TEXCOORD1 * 0.001000000047497451305389404296875);
}

