#version 330

layout(std140) uniform Globals
{
    layout(row_major) mat4 world;
    layout(row_major) mat4 viewProjection;
    vec3 worldLightPos;
    vec3 cameraPos;
    float lightPower;
    float lightBrightness;
    vec4 lightColor;
    vec4 lampColor;
    float finCount;
    float finDepth;
    float hotspotStretch;
    vec4 lantern_pixel_offset;
} globals;

uniform sampler2D smp0;

in vec2 v_TEXCOORD0;
in vec4 v_TEXCOORD1;
in vec3 v_TEXCOORD2;
layout(location = 0) out vec4 o_COLOR0;

mat4 spvWorkaroundRowMajor(mat4 wrap) { return wrap; }

void main()
{
    vec3 _226 = v_TEXCOORD1.xyz - globals.worldLightPos;
    vec3 _231 = normalize((spvWorkaroundRowMajor(globals.world) * vec4(0.0, 1.0, 0.0, 0.0)).xyz);
    float _234 = dot(_226, _231);
    float _272 = (-globals.finDepth) * abs(2.0 * fract(v_TEXCOORD0.y * globals.finCount) + (-1.0)) + 1.0;
    vec4 _276 = texture(smp0, v_TEXCOORD0);
    o_COLOR0 = (_276 * ((dot(v_TEXCOORD2, normalize(_226)) * (1.0 - clamp(pow(length(((_226 - (_231 * _234)) / vec3(globals.hotspotStretch)) + (_231 * _234)), globals.lightPower) * globals.lightBrightness, 0.0, 1.0))) * _272)) * globals.lightColor + (((globals.lampColor * 0.5) * _276) * (0.25 * _272 + 0.75));
}

