#version 330

in vec2 v_TEXCOORD0;
layout(location = 0) out vec4 o_COLOR0;

void main()
{
    o_COLOR0 = vec4(v_TEXCOORD0, 0.0, 1.0);
}

