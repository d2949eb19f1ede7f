#version 330

layout(std140) uniform Globals
{
    layout(row_major) mat4 world;
    layout(row_major) mat4 viewProjection;
    vec3 lightDirection;
    vec4 lightColor;
    vec4 lantern_pixel_offset;
} globals;

in vec2 v_TEXCOORD0;
in vec3 v_TEXCOORD1;
layout(location = 0) out vec4 o_COLOR0;

void main()
{
    o_COLOR0 = (globals.lightColor * clamp(dot(normalize(v_TEXCOORD1), -globals.lightDirection), 0.0, 1.0)) * vec4(v_TEXCOORD0, 1.0, 1.0);
}

