#version 450

layout(set = 0, binding = 0, std140) uniform Globals
{
    layout(row_major) mat4 worldViewProj;
    vec3 eyePosition;
} globals;

layout(location = 0) in vec4 a_POSITION0;
layout(location = 2) in vec3 a_NORMAL0;
layout(location = 8) in vec2 a_TEXCOORD0;
layout(location = 0) out vec2 v_TEXCOORD0;
layout(location = 1) out vec3 v_TEXCOORD1;
layout(location = 2) out vec3 v_TEXCOORD2;

void main()
{
    gl_Position = globals.worldViewProj * a_POSITION0;
    v_TEXCOORD0 = a_TEXCOORD0;
    v_TEXCOORD1 = a_NORMAL0;
    v_TEXCOORD2 = a_POSITION0.xyz - globals.eyePosition;
}

