#version 330

in vec3 v_TEXCOORD0;
layout(location = 0) out vec4 o_COLOR0;
layout(location = 1) out vec4 o_COLOR1;

void main()
{
    o_COLOR0 = vec4(v_TEXCOORD0, 1.0);
    o_COLOR1 = vec4(0.5, 0.5, 0.5, 1.0);
}

