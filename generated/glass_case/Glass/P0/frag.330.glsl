#version 330

layout(std140) uniform Globals
{
    layout(row_major) mat4 world;
    layout(row_major) mat4 viewProjection;
    vec3 cameraPos;
    vec4 glassColor;
    float rimStrength;
    vec4 lantern_pixel_offset;
} globals;

in vec3 v_TEXCOORD0;
in vec3 v_TEXCOORD1;
layout(location = 0) out vec4 o_COLOR0;

void main()
{
    float _142 = 1.0 - abs(dot(normalize(v_TEXCOORD0), normalize(v_TEXCOORD1)));
    o_COLOR0 = vec4((globals.glassColor.xyz * (0.25 * normalize(v_TEXCOORD0).y + 0.75)) + vec3(globals.rimStrength * _142), clamp(globals.rimStrength * _142 + globals.glassColor.w, 0.0, 1.0));
}

