#version 330

in vec3 v_TEXCOORD3;
in vec3 v_TEXCOORD4;
in vec3 v_TEXCOORD5;
layout(location = 0) out vec4 o_COLOR0;

void main()
{
    o_COLOR0 = vec4(v_TEXCOORD3.y, v_TEXCOORD4.x, v_TEXCOORD5.y, 1.0);
}

