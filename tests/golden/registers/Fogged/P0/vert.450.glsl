#version 450

layout(set = 0, binding = 0, std140) uniform Globals
{
    layout(row_major) mat4 worldViewProj;
    vec4 fogColor;
    float fogDensity;
    vec4 ambient;
    vec4 unregistered;
} globals;

layout(location = 0) in vec4 a_POSITION0;
layout(location = 8) in vec2 a_TEXCOORD0;
layout(location = 0) out vec2 v_TEXCOORD0;
layout(location = 1) out float v_TEXCOORD1;

void main()
{
    vec4 _134 = globals.worldViewProj * a_POSITION0;
    gl_Position = _134;
    v_TEXCOORD0 = a_TEXCOORD0;
    v_TEXCOORD1 = exp((-globals.fogDensity) * _134.z);
}

