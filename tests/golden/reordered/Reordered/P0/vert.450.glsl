#version 450

layout(set = 0, binding = 0, std140) uniform Globals
{
    layout(row_major) mat4 worldViewProj;
} globals;

layout(location = 0) in vec4 a_POSITION0;
layout(location = 2) in vec3 a_NORMAL0;
layout(location = 8) in vec2 a_TEXCOORD0;
layout(location = 3) in vec4 a_COLOR0;
layout(location = 0) out vec2 v_TEXCOORD0;
layout(location = 1) out vec3 v_TEXCOORD1;
layout(location = 10) out vec4 v_COLOR0;
layout(location = 3) out float v_TEXCOORD3;

void main()
{
    vec4 _194 = globals.worldViewProj * a_POSITION0;
    gl_Position = _194;
    v_TEXCOORD0 = a_TEXCOORD0;
    v_TEXCOORD1 = a_NORMAL0;
    v_COLOR0 = clamp(a_COLOR0, vec4(0.0), vec4(1.0));
    v_TEXCOORD3 = _194.z / _194.w;
}

