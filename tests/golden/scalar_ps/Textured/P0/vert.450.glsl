#version 450

layout(set = 0, binding = 0, std140) uniform Globals
{
    vec2 scroll;
} globals;

layout(location = 0) in vec4 a_POSITION0;
layout(location = 8) in vec2 a_TEXCOORD0;
layout(location = 0) out vec2 v_TEXCOORD0;

void main()
{
    gl_Position = a_POSITION0;
    v_TEXCOORD0 = a_TEXCOORD0 + globals.scroll;
}

