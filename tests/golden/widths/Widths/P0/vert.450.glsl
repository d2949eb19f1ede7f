#version 450

layout(location = 0) in vec4 a_POSITION0;
layout(location = 0) out vec2 v_TEXCOORD0;

void main()
{
    gl_Position = a_POSITION0;
    v_TEXCOORD0 = vec2(0.25, 0.75);
}

