#version 450

layout(set = 0, binding = 0, std140) uniform Globals
{
    layout(row_major) mat4 world;
    layout(row_major) mat4 viewProjection;
    vec4 tint;
    float gain;
} _25;

layout(location = 0) in vec3 a_POSITION0;
layout(location = 8) in vec2 a_TEXCOORD0;
layout(location = 0) out vec2 v_TEXCOORD0;
layout(location = 1) out vec3 v_TEXCOORD1;

void main()
{
    vec4 _90 = _25.world * vec4(a_POSITION0, 1.0);
    v_TEXCOORD0 = a_TEXCOORD0;
    v_TEXCOORD1 = _90.xyz;
    gl_Position = _25.viewProjection * _90;
}

